"""Attitude (coning/sculling) errors: Savage's formulas on FRFs, rates, time-domain simulation."""
