# generated: variables for figures/fig-A1.gp
tier = 'paper'
version = '0.1.0 31bebe3f'
n_dense = 3
n_loose = 3
