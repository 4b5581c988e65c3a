# generated: variables for figures/fig-8.gp
tier = 'paper'
version = '0.1.0 26eb37f0'
n_extra = 12
n_fixed = 3
n_sweep = 105
