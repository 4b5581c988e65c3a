# generated: variables for figures/fig-6.gp
tier = 'paper'
version = '0.1.0 f6f02817'
n_fixed = 1
n_vibrated = 5
