"""Design studies: parameter sweeps, Monte Carlo tolerances and isolator tuning."""
