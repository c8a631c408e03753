"""Planted faults in an exported ``tangent_unit.v``: the real module renamed and wrapped in a
``tangent_unit`` with the same ports that is wrong in one way a bench must notice."""

from tangent_unit.rtl.export import port_table

__all__ = ["FAULTS", "plant"]

_INNER = "tangent_unit_planted_inner"

#: Fault name -> what the wrapper does differently.
FAULTS = {
    "flip-bit": "the LSB of out_z inverted whenever out_x is odd",
    "ignore-out-ready": "the unit sees out_ready high always: outputs move (and are lost) "
                        "while the consumer stalls",
    "in-ready-high": "in_ready stuck high: vectors offered while the unit is busy are lost",
}


def plant(verilog, config, fault):
    """``verilog`` (an exported ``tangent_unit.v`` of ``config``) with ``fault`` planted."""
    if fault not in FAULTS:
        raise ValueError(f"unknown fault {fault!r}")
    if verilog.count("module tangent_unit(") != 1:
        raise ValueError("the Verilog has no one `module tangent_unit(`")
    inner = verilog.replace("module tangent_unit(", f"module {_INNER}(")
    ports = port_table(config)
    decls, conns = [], []
    for name, info in ports.items():
        width = f"[{info['width'] - 1}:0] " if info["width"] > 1 else ""
        decls.append(f"  {'input' if info['direction'] == 'in' else 'output'} {width}{name};")
        wire = f"w_{name}" if info["direction"] == "out" else name
        if info["direction"] == "out":
            decls.append(f"  wire {width}{wire};")
        conns.append(f".{name}({wire})")
    body = {name: f"  assign {name} = w_{name};" for name, info in ports.items()
            if info["direction"] == "out"}
    if fault == "flip-bit":
        body["out_z"] = "  assign out_z = w_out_z ^ {{" + str(ports["out_z"]["width"] - 1) \
            + "{1'b0}}, w_out_x[0]};"
    elif fault == "ignore-out-ready":
        conns[list(ports).index("out_ready")] = ".out_ready(1'b1)"
    else:
        body["in_ready"] = "  assign in_ready = 1'b1;"
    wrapper = (f"\nmodule tangent_unit({', '.join(ports)});\n" + "\n".join(decls) + "\n"
               + f"  {_INNER} planted({', '.join(conns)});\n" + "\n".join(body.values())
               + "\nendmodule\n")
    return inner + wrapper
