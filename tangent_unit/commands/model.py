"""``tangent-unit model``: run the bit-exact model on a stream of float vectors."""

import io

import numpy as np

from models.fixed_model import transform_floats
from ._common import add_config_argument, atomic_write, config_from_args

__all__ = ["HELP", "add_arguments", "run"]

HELP = "run the bit-exact model on IN.npy (n, 6: ax ay az nx ny nz) and write OUT.npz"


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
    buffer = io.BytesIO()
    np.savez(buffer, out=out, codes=result.codes, flags=result.flags)
    atomic_write(args.output, buffer.getvalue())
    flagged = int(np.count_nonzero(result.flags))
    print(f"{len(out)} vectors through {config.name}: {flagged} flagged -> {args.output}")
    return 0
