# generated: variables for figures/fig-1.gp
tier = 'paper'
version = '0.1.0 f6f02817'
n_snapshot = 1
