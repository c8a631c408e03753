"""``tangent-unit model``: run the bit-exact model on a stream of float vectors."""

import io
import sys

import numpy as np

from tangent_unit.models.errors import UserError
from tangent_unit.models.fixed_model import encode_inputs, transform_floats
from tangent_unit.models.flags import in_asset_frame
from ._common import add_config_argument, atomic_write, config_from_args

__all__ = ["add_arguments", "run"]

#: A normal N with | |N| - 1 | above this is counted in a warning: the transform assumes a
#: unit N (it is then a rotation). 0.01 is far above what rounding N to the input format
#: does (under 1e-4 for s1.14) and above the length error of normals stored with 8 bits a
#: component (under 0.007), so it flags only normals that were never normalized. A is not
#: checked: its length only scales the output.
UNIT_TOLERANCE = 0.01


def add_arguments(parser):
    add_config_argument(parser)
    parser.add_argument("input", metavar="IN.npy",
                        help="float64 array of shape (n, 6); for a configuration in the "
                             "asset's frame also (n, 9), the last three the cosine, sine and "
                             "handedness (+-1) of the asset's frame (else the identity)")
    parser.add_argument("output", metavar="OUT.npz",
                        help="gets out (n, 3) float64, codes (n, 3) int64, flags (n,) int64")


def run(args):
    if not args.output.endswith(".npz"):
        args._parser.error(f"OUT must end in .npz, not {args.output!r}")
    config = config_from_args(args)
    vectors = load_vectors(args.input)
    frame = None
    if in_asset_frame(config) and vectors.ndim == 2 and vectors.shape[1] == 9:
        vectors, frame = vectors[:, :6], vectors[:, 6:]
    try:
        encode_inputs(vectors, config)      # the model's checks of shape, type and values
        out, result = transform_floats(vectors, config, frame=frame)
    except ValueError as error:
        raise UserError(str(error)) from None
    _warn_non_unit(vectors)
    buffer = io.BytesIO()
    np.savez(buffer, out=out, codes=result.codes, flags=result.flags)
    atomic_write(args.output, buffer.getvalue())
    flagged = int(np.count_nonzero(result.flags))
    print(f"{len(out)} vectors through {config.name}: {flagged} flagged -> {args.output}")
    return 0


#: What a file starts with: an .npy array, and a zip archive (an .npz).
_NPY_MAGIC = b"\x93NUMPY"
_ZIP_MAGIC = b"PK\x03\x04"
_EXPECTED = "model reads an .npy file of one (n, 6) float array"


def load_vectors(path):
    """The array in the .npy file ``path``, never unpickled.

    Raises
    ------
    UserError
        The file cannot be read, or is not an .npy array of numbers (each case named).
    """
    try:
        with open(path, "rb") as file:
            magic = file.read(len(_NPY_MAGIC))
            if magic.startswith(_ZIP_MAGIC):
                raise UserError(f"{path!r} is an .npz archive; {_EXPECTED}")
            if magic != _NPY_MAGIC:
                raise UserError(f"{path!r} is not a NumPy .npy file")
            try:
                file.seek(0)
                version = np.lib.format.read_magic(file)
                header = {(1, 0): np.lib.format.read_array_header_1_0,
                          (2, 0): np.lib.format.read_array_header_2_0}.get(version)
                if header is not None and header(file)[2].hasobject:
                    raise UserError(f"{path!r} holds Python objects (a pickled array), not "
                                    f"numbers; {_EXPECTED}")
                file.seek(0)
                return np.load(file, allow_pickle=False)
            except UserError:
                raise
            except (ValueError, EOFError) as error:     # NumPy's checks of the file
                raise UserError(f"cannot read {path!r} as a .npy array: {error}") from None
    except OSError as error:
        raise UserError(f"cannot read {path!r}: {error.strerror}") from None


def _warn_non_unit(vectors):
    """Say on stderr how many normals are not unit vectors (the run goes on)."""
    # A length that overflows is infinite, and not unit: no RuntimeWarning of NumPy's.
    with np.errstate(over="ignore", invalid="ignore"):
        length = np.linalg.norm(np.asarray(vectors, dtype=np.float64)[:, 3:], axis=1)
    count = int(np.count_nonzero(np.abs(length - 1) > UNIT_TOLERANCE))
    if count:
        print(f"tangent-unit model: warning: {count} of {len(length)} normals are not unit "
              f"vectors (| |N| - 1 | > {UNIT_TOLERANCE}): the transform is not a rotation; "
              f"normalize N first", file=sys.stderr)
