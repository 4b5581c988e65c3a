# generated: variables for figures/flow-range.gp
tier = 'paper'
version = '0.1.0 31bebe3f'
n_fixed = 2
n_vibrated = 1
