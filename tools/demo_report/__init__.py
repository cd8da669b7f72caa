"""tools/demo-report's pieces: reading a demo run, its numbers, its figures, its README."""
