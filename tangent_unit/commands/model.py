"""``tangent-unit model``: run the bit-exact model on a stream of float vectors."""

import io
import sys

import numpy as np

from models.fixed_model import transform_floats
from ._common import add_config_argument, atomic_write, config_from_args

__all__ = ["HELP", "add_arguments", "run"]

HELP = "run the bit-exact model on IN.npy (n, 6: ax ay az nx ny nz) and write OUT.npz"

#: A normal N with | |N| - 1 | above this is counted in a warning: the transform assumes a
#: unit N (it is then a rotation). 0.01 is far above what rounding N to the input format
#: does (under 1e-4 for s1.14) and above the length error of normals stored with 8 bits a
#: component (under 0.007), so it flags only normals that were never normalized. A is not
#: checked: its length only scales the output.
UNIT_TOLERANCE = 0.01


def add_arguments(parser):
    add_config_argument(parser)
    parser.add_argument("input", metavar="IN.npy", help="float64 array of shape (n, 6)")
    parser.add_argument("output", metavar="OUT.npz",
                        help="gets out (n, 3) float64, codes (n, 3) int64, flags (n,) int64")


def run(args):
    config = config_from_args(args)
    if not args.output.endswith(".npz"):
        args._parser.error(f"OUT must end in .npz, not {args.output!r}")
    try:
        vectors = np.load(args.input, allow_pickle=False)
    except (OSError, ValueError) as error:
        args._parser.error(f"cannot read {args.input!r} as a .npy array: {error}")
    out, result = transform_floats(vectors, config)
    _warn_non_unit(vectors)
    buffer = io.BytesIO()
    np.savez(buffer, out=out, codes=result.codes, flags=result.flags)
    atomic_write(args.output, buffer.getvalue())
    flagged = int(np.count_nonzero(result.flags))
    print(f"{len(out)} vectors through {config.name}: {flagged} flagged -> {args.output}")
    return 0


def _warn_non_unit(vectors):
    """Say on stderr how many normals are not unit vectors (the run goes on)."""
    length = np.linalg.norm(np.asarray(vectors, dtype=np.float64)[:, 3:], axis=1)
    count = int(np.count_nonzero(np.abs(length - 1) > UNIT_TOLERANCE))
    if count:
        print(f"tangent-unit model: warning: {count} of {len(length)} normals are not unit "
              f"vectors (| |N| - 1 | > {UNIT_TOLERANCE}): the transform is not a rotation; "
              f"normalize N first", file=sys.stderr)
