"""Frequency responses: FRFs, sine, mount deflections and forces, FRF peaks."""
