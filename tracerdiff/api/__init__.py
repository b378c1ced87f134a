"""Layer 4: the public functions (re-exported by `tracerdiff`).

hcs        temperature_ratio, c1, c2, zeta_star, reference_state
transport  diffusion, diffusion_ratio, nu_star, Lambda, D0_1, D0_2
auto       the model ladder of diffusion(order="auto")
options    the keyword checks every public function shares, and Result assembly
"""
