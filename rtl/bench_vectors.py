"""Test vectors for the export's own benches: inputs for every port the sheet lists, and the
outputs and flags the bit-exact model gives for them.

The self-checking Verilog bench (``tb_tangent_unit.v``) reads them from
``tangent_unit_vectors.hex``; the cocotb bench (``test_tangent_unit_cocotb.py``) makes the
same inputs with :func:`stimulus` and asks the model itself (:func:`expected`).
"""

import numpy as np

from tangent_unit.models.config import Config, preset, preset_names
from tangent_unit.models.families.classic.config import CLASSIC_PRESETS
from tangent_unit.models.fixed_model import encode_frame, run_vectors
from tangent_unit.models.flags import rtl_flag_bits, rtl_flags
from tangent_unit.models.reference import normalize
from .export import port_table

__all__ = ["VECTORS_FILE", "VECTORS", "SEED", "input_ports", "output_ports", "stimulus", "expected",
           "vectors_text", "sheet_config"]

#: The vectors file of the export.
VECTORS_FILE = "tangent_unit_vectors.hex"
#: Vectors in the export's file, and the seed they are drawn with.
VECTORS = 512
SEED = 2024
#: Of them, this many stress cases (the pole, |Ny| near 1, extreme and zero codes) first.
_STRESS = 48
_OUTPUTS = ("out_x", "out_y", "out_z", "out_flags")


def input_ports(config):
    """The payload input ports of ``config``'s unit, ``[(name, width)]`` in port order."""
    return [(name, info["width"]) for name, info in port_table(config).items()
            if info["direction"] == "in" and name.startswith("in_") and name != "in_valid"]


def output_ports(config):
    """``[(name, width)]`` of ``out_x``, ``out_y``, ``out_z``, ``out_flags``."""
    table = port_table(config)
    return [(name, table[name]["width"]) for name in _OUTPUTS]


def _triples(config):
    """The vector inputs: ``[name]`` of each ``in_NAMEx``, ``in_NAMEy``, ``in_NAMEz`` run."""
    names = [name for name, _ in input_ports(config)]
    return [name[3:-1] for k, name in enumerate(names) if name.endswith("x")
            and names[k + 1:k + 3] == [f"{name[:-1]}y", f"{name[:-1]}z"]]


def _unit_frames(n, rng):
    """T, B completing each unit N to a right-handed orthonormal frame."""
    t = normalize(np.cross(rng.normal(size=n.shape), n))
    return t, np.cross(n, t)


def _stress_normals(count, fmt, rng):
    """Normals at and near the pole, on the equator, beyond 1.0 and at the extreme codes."""
    one = 1 << fmt.frac_bits
    ny = np.array([one, -one, fmt.max_code, fmt.min_code, 0, one - 1, -(one - 1), one - 2,
                   one - 4, one - 16, -(one - 16), one - 64])
    ny = np.resize(ny, count)
    beta = rng.uniform(-np.pi, np.pi, count)
    horiz = np.sqrt(np.clip(1.0 - (ny / one) ** 2, 0.0, 1.0))
    n, _ = fmt.encode(np.stack([horiz * np.sin(beta), ny / one, horiz * np.cos(beta)], 1))
    n[:, 1] = ny
    extremes = [[fmt.max_code] * 3, [fmt.min_code] * 3, [0, 0, 0],
                [fmt.min_code, fmt.max_code, fmt.min_code]]
    if count >= 2 * len(extremes):
        n[count - len(extremes):] = extremes
    return n


def stimulus(config, count=VECTORS, *, seed=SEED):
    """``count`` input vectors for ``config``'s unit: the first ones stress cases (N at the
    pole, at |Ny| one to 64 codes below 1.0, beyond 1.0, extreme and zero codes), the rest
    unit vectors uniform on the sphere; T, B (where the unit takes them) complete N to an
    orthonormal frame; ``in_cull`` random bits, the asset frame a random rotation and
    handedness. Deterministic for a ``seed``.

    Returns
    -------
    columns : dict, input port name -> (count,) int64 codes, in port order
    """
    if not isinstance(count, int) or isinstance(count, bool) or count < 1:
        raise ValueError(f"`count` must be an int >= 1, not {count!r}")
    rng = np.random.default_rng(seed)
    fmt = config.in_format
    vectors = {name: normalize(rng.normal(size=(count, 3))) for name in _triples(config)}
    stress = min(_STRESS, count // 4)
    codes = {name: fmt.encode(v)[0] for name, v in vectors.items()}
    if "n" in codes:
        codes["n"][:stress] = _stress_normals(stress, fmt, rng)
        if "t" in vectors and "b" in vectors:
            t, b = _unit_frames(vectors["n"], rng)
            codes["t"], codes["b"] = fmt.encode(t)[0], fmt.encode(b)[0]
    columns = {}
    for name, width in input_ports(config):
        base = name[3:]
        if base[:-1] in codes and base[-1] in "xyz":
            columns[name] = codes[base[:-1]][:, "xyz".index(base[-1])].copy()
    if "in_cull" in dict(input_ports(config)):
        columns["in_cull"] = rng.integers(0, 2, count)
    if "in_fc" in dict(input_ports(config)):
        angle = rng.uniform(-np.pi, np.pi, count)
        hand = np.where(rng.integers(0, 2, count) == 1, -1.0, 1.0)
        frame = encode_frame(np.stack([np.cos(angle), np.sin(angle), hand], 1), config)
        for k, name in enumerate(("in_fc", "in_fs", "in_fw")):
            columns[name] = np.ascontiguousarray(frame[:, k])
    missing = [name for name, _ in input_ports(config) if name not in columns]
    if missing:
        raise ValueError(f"no stimulus for the input ports {', '.join(missing)}")
    return {name: columns[name].astype(np.int64) for name, _ in input_ports(config)}


def expected(config, columns):
    """The bit-exact model on ``columns`` (:func:`stimulus`): ``(codes, flags)``, (n, 3) int64
    output codes and (n,) int64 the flag bits ``out_flags`` carries."""
    vectors = [np.stack([columns[f"in_{name}{axis}"] for axis in "xyz"], axis=1)
               for name in _triples(config)]
    triple_ports = {f"in_{name}{axis}" for name in _triples(config) for axis in "xyz"}
    vectors += [columns[name] for name, _ in input_ports(config) if name not in triple_ports]
    result = run_vectors(vectors, config)
    return result.codes, rtl_flags(result.flags, config)


def vectors_text(config, count=VECTORS, *, seed=SEED):
    """``tangent_unit_vectors.hex``: one vector a line, every input port then ``out_x out_y
    out_z out_flags`` in two's complement hex of the port's width, for ``$readmemh`` (one
    word each, comments ``//``)."""
    columns = stimulus(config, count, seed=seed)
    codes, flags = expected(config, columns)
    fields = [(name, width, columns[name]) for name, width in input_ports(config)]
    fields += [(name, width, codes[:, k]) for k, (name, width)
               in enumerate(output_ports(config)[:3])]
    fields.append(("out_flags", rtl_flag_bits(config), flags))
    digits = [-(-width // 4) for _, width, _ in fields]
    words = np.stack([values & ((1 << width) - 1) for _, width, values in fields], axis=1)
    head = (f"// {config.name}: {count} vectors (seed {seed}) from the bit-exact model, one a "
            f"line: {' '.join(name for name, _, _ in fields)}\n")
    body = "\n".join(" ".join(f"{int(w):0{d}x}" for w, d in zip(row, digits))
                     for row in words.tolist())
    return head + body + "\n"


def sheet_config(data):
    """The configuration a sheet's ``config`` entry (``Config.to_dict()``) describes: the
    preset (or baseline preset) of its name where that is the same dictionary, else
    :meth:`Config.from_dict`."""
    name = data.get("name")
    known = (CLASSIC_PRESETS.get(name) if name in CLASSIC_PRESETS else
             preset(name) if name in preset_names() else None)
    if known is not None and known.to_dict() == data:
        return known
    return Config.from_dict(data)
