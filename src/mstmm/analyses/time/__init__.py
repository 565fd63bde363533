"""Time domain: transient responses (Newmark on the tree, FFT route), sample peaks, static overload."""
