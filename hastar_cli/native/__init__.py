"""The optional compiled kernels (C) and their loader; everything works without them."""
