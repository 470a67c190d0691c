horizon: 10
#--set
problem.lengthscale={a: &a0 [x,x,x,x,x,x,x,x], k1: &a1 [*a0,*a0,*a0,*a0,*a0,*a0,*a0,*a0], k2: &a2 [*a1,*a1,*a1,*a1,*a1,*a1,*a1,*a1], k3: &a3 [*a2,*a2,*a2,*a2,*a2,*a2,*a2,*a2], k4: &a4 [*a3,*a3,*a3,*a3,*a3,*a3,*a3,*a3], k5: &a5 [*a4,*a4,*a4,*a4,*a4,*a4,*a4,*a4], k6: &a6 [*a5,*a5,*a5,*a5,*a5,*a5,*a5,*a5], k7: &a7 [*a6,*a6,*a6,*a6,*a6,*a6,*a6,*a6], k8: &a8 [*a7,*a7,*a7,*a7,*a7,*a7,*a7,*a7]}
