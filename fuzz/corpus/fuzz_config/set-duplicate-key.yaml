#--set
problem={name: branin, name: ackley}
