# generated: variables for figures/fig-A2.gp
tier = 'paper'
version = '0.1.0 8084317b'
n_A = 3
n_f = 3
