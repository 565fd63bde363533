"""Analyses built on the solvers: frequency responses and modes."""
