"""Table arithmetic that every ROM shares: a float-style (segmented) address of unsigned
codes, and two tables packed into one word per cell."""

import numpy as np

__all__ = ["segmented_address", "pack_words", "METADATA_BANDS"]

#: The |Ny| bands over which a ROM's metadata also gives the worst relative error
#: (:func:`models.romfile.rom_metadata`).
METADATA_BANDS = (0.5, 0.9, 0.99, 0.999)


def segmented_address(u, mbits, out=None):
    """Float-style address of the unsigned codes ``u``: u below 2**mbits is its own address
    (like a float's subnormals); above, the leading-one position e gives the segment
    e - mbits + 1 and the mbits bits below the leading one the cell."""
    exponent = np.frexp(u.astype(np.float64))[1].astype(np.int64) - 1
    mantissa = np.right_shift(u, np.maximum(exponent - mbits, 0)) & ((1 << mbits) - 1)
    segment = np.maximum(exponent - mbits + 1, 0)
    return np.bitwise_or(segment << mbits, mantissa, out=out)


def pack_words(low, high, low_format, low_name, high_name):
    """Two tables as one word per cell: ``low`` (codes of ``low_format``) in the low bits,
    the non-negative ``high`` above them, as wide as its largest value needs.

    Returns
    -------
    words : (entries,) int64
    width : int, bits of a word
    layout : str, what the bits hold
    """
    width = low_format.width
    high_width = max(int(high.max()).bit_length(), 1)
    return (low | (high << width), width + high_width,
            f"{low_name} ({low_format}) in bits 0-{width - 1}, {high_name} in bits "
            f"{width}-{width + high_width - 1}")
