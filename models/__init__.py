"""What the unit computes: float references, the bit-exact fixed-point model, the ROM and the
error budget. NumPy only."""
