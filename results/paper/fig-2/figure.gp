# generated: variables for figures/fig-2.gp
tier = 'paper'
version = '0.1.0 f6f02817'
n_fixed = 3
n_vibrated = 3
