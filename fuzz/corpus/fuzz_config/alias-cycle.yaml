# an alias inside the node it names
problem:
  lengthscale: &a [1, *a]
