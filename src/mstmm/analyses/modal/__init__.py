"""Natural frequencies (Sturm-count search), mode shapes and modal tables."""
