"""Random vibration: PSD integrals on grids and adaptive panels, RMS, design batches."""
