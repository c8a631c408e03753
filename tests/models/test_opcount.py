import numpy as np
import pytest

from tangent_unit.models.classic import classic_transform
from tangent_unit.models.config import Config, preset
from tangent_unit.models.datapaths import datapath
from tangent_unit.models.opcount import OpCounter, count_classic_ops, count_model_ops
from tangent_unit.models.reference import implicit_frame, normalize, tbn_transform
from tests.tolerances import FLOAT_IDENTITY


@pytest.mark.parametrize("name", ["paper", "paper-ii2", "paper-pipelined"])
def test_paper_does_8_multiplications_4_additions_1_rom_read(name):
    ops = count_model_ops(preset(name))
    assert ops["matches_model"]
    assert (ops["multiplications"], ops["additions"], ops["rom_reads"]) == (8, 4, 1)
    assert ops["rounding_additions"] == 0 and ops["other"] == 0
    assert ops["detail"]["run: multiply"] == 8


def test_rounding_adders_count_as_additions():
    ops = count_model_ops(preset("accurate"))
    assert ops["matches_model"]
    # D, Xn, Yn, x, y, z are rounded to nearest: one half-ulp adder each.
    assert (ops["multiplications"], ops["additions"], ops["rounding_additions"],
            ops["rom_reads"]) == (8, 10, 6, 1)
    one = count_model_ops(Config(name="one", out_rounding="nearest"))
    assert (one["additions"], one["rounding_additions"]) == (7, 3)


def test_classic_tbn_does_9_plus_6_and_the_normalization():
    ops = count_classic_ops()
    assert ops["matches_reference"]
    assert ops["transform"] == {"multiplications": 9, "additions": 6}
    assert ops["normalization"] == {"multiplications": 6, "additions": 2, "square_roots": 1,
                                    "divisions": 1}
    assert ops["other"] == 0


def test_counter_records_ufuncs_and_functions():
    counter = OpCounter()
    x = counter.wrap(np.arange(5))
    y = np.multiply(x, x)
    y += x
    np.take(np.arange(100), x, out=y)
    assert [(op, method, elements) for op, method, _, elements in counter.calls] == [
        ("multiply", "__call__", 5), ("add", "__call__", 5), ("take", "function", 5)]
    np.testing.assert_array_equal(y.view(np.ndarray), np.arange(5))


def test_classic_transform_is_the_reference():
    rng = np.random.default_rng(4)
    a, n = normalize(rng.normal(size=(50, 3))), normalize(rng.normal(size=(50, 3)))
    t, b = implicit_frame(n)
    np.testing.assert_allclose(classic_transform(a, t, b, n), tbn_transform(a, t, b, n),
                               rtol=0, atol=FLOAT_IDENTITY)


@pytest.mark.parametrize("call, message", [
    (lambda: classic_transform(np.zeros((2, 2)), np.zeros((2, 3)), np.zeros((2, 3)),
                               np.zeros((2, 3))), r"^`a` must have shape \(m, 3\), not \(2, 2\)$"),
    (lambda: count_model_ops(preset("paper"), count=0),
     r"^`count` must be a positive integer, not 0$"),
    (lambda: count_classic_ops(count=1.5), r"^`count` must be a positive integer, not 1\.5$"),
])
def test_errors(call, message):
    with pytest.raises(ValueError, match=message):
        call()


@pytest.mark.parametrize("config", [preset("paper-asset"), preset("floor-asset"),
                                    preset("paper").replace(name="paper-skip", skip="facing")],
                         ids=["paper-asset", "floor-asset", "paper-skip"])
def test_ports_beyond_a_and_n_are_fed(config):
    # A unit in the asset's frame (fc, fs, fw) or with run-time skip (cull) is counted with
    # its extra ports fed, and the count is the graph's.
    ops = count_model_ops(config, count=64)
    assert ops["matches_model"]
    assert ops["multiplications"] == datapath(config).op_count()["multiplications"]
