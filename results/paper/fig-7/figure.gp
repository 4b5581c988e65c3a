# generated: variables for figures/fig-7.gp
tier = 'paper'
version = '0.1.0 a750fea8'
n_a = 3
n_b = 15
