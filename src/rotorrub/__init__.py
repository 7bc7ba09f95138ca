"""rotorrub: nonlinear dynamics of a rub-impact rotor-disk-bearing system."""
