# generated: variables for figures/fig-4.gp
tier = 'paper'
version = '0.1.0 8084317b'
n_fixed = 3
