"""``tangent-unit fit``: fit the unit to a scene (a built-in one or a glTF file, .glb or .gltf):
the cure its UVs need (:mod:`scenes.uvs`: the converted map, or the asset's frame where
shared or mirrored UVs give texels to frames that disagree), the reference axis its pixels
keep far from the pole, the cheapest ROM and widths whose picture stays within a budget of
formula (9)'s distance from the classic picture, its resources from synthesis, and the
configuration saved as JSON."""

import math

from tangent_unit.fpga import TARGETS, ToolError, synthesize, target
from tangent_unit.jobs import SweepError, add_jobs_arguments, executor_of, sweep_failed
from tangent_unit.models.files import atomic_write, check_writable
from tangent_unit.scenes import SCENES
from tangent_unit.scenes.fit import DEFAULT_BUDGET, fit_scene
from tangent_unit.scenes.formats import files_text, path_metavar
from ..cli import CommandError
from ._common import print_json
from ._progress import add_quiet_argument, busy
from .scene import MAX_SIZE, load_scene_telling

__all__ = ["add_arguments", "run", "JSON_KEYS"]

#: The keys ``--json`` prints first, in this order (more follow them).
JSON_KEYS = ("scene", "config", "rom_bits", "paper_rom_bits", "dsp", "lut", "psnr_db",
             "worst_levels")


def _budget(text):
    if text == "paper":
        return text
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not value > 0 or math.isinf(value):
        raise ValueError
    return value


_budget.__name__ = "budget"       # argparse's message: "invalid budget value: 'x'"


def add_arguments(parser):
    parser.add_argument("--scene", required=True, metavar=f"NAME|{path_metavar()}",
                        help=f"a built-in scene ({', '.join(SCENES)}) or "
                             f"{files_text(versions=True)} with a normal map")
    parser.add_argument("--budget", type=_budget, default=DEFAULT_BUDGET, metavar="LEVELS",
                        help=f"8-bit levels by which any pixel may be farther from the "
                             f"classic picture than float64 formula (9)'s (default: "
                             f"{DEFAULT_BUDGET}); 'paper': no pixel more and no more "
                             f"root-mean-square than paper's picture")
    parser.add_argument("-o", "--output", metavar="FILE.json",
                        help="write the chosen configuration here (default: fit-SCENE.json)")
    parser.add_argument("--size", type=int, default=512, metavar="PIXELS",
                        help="the picture's width and height (default: 512)")
    parser.add_argument("--target", default="ecp5-25k", metavar="|".join(TARGETS),
                        help="the FPGA whose DSP and LUT counts are reported (default: "
                             "ecp5-25k; synthesis results are cached)")
    parser.add_argument("--no-synth", action="store_true",
                        help="do not synthesize: dsp and lut are null")
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
    add_jobs_arguments(parser, default=1, why=", since a candidate takes about 0.1 s at 512 "
                                              "pixels, less than a worker's start")
    add_quiet_argument(parser)


def run(args):
    if not 16 <= args.size <= MAX_SIZE:
        args._parser.error(f"--size must be between 16 and {MAX_SIZE}, not {args.size}")
    try:
        target(args.target)
    except ValueError as error:
        args._parser.error(str(error))
    scene = load_scene_telling(args.scene, "fit")
    output = args.output or f"fit-{scene.name}.json"
    if not output.endswith(".json"):
        args._parser.error(f"--output must end in .json, not {output!r}")
    check_writable(output)                  # before the work, not after it
    try:
        workers, scheduler = executor_of(args)
    except ValueError as error:
        args._parser.error(str(error))
    with busy(args, f"fitting {scene.name}"):
        try:
            result = fit_scene(scene, budget=args.budget, size=args.size, workers=workers,
                               scheduler=scheduler)
        except ValueError as error:
            raise CommandError(str(error)) from None
        except SweepError as error:
            raise CommandError(sweep_failed(error)) from None
        summary = dict(result.summary)
        if not args.no_synth:
            try:
                synth = synthesize(result.config, args.target)
            except ToolError as error:
                raise CommandError(str(error)) from None
            summary.update(dsp=synth["dsp"], lut=synth["lut"], target=args.target)
    atomic_write(output, result.config.to_json() + "\n")
    summary["saved"] = output
    if args.json:
        print_json({**{k: summary[k] for k in JSON_KEYS}, **summary})
        return 0
    c = result.config
    saving = 1 - summary["rom_bits"] / summary["paper_rom_bits"]
    psnr = summary["psnr_db"]
    uvs = summary["uvs"]
    print(f"{scene.name}: UVs {uvs['shared']:.1%} of the map's texels shared, "
          f"{uvs['disagree']:.1%} claimed by frames that disagree, {uvs['mirrored']:.1%} of "
          f"the triangles mirrored: {uvs['verdict']}; cure: {summary['cure']}")
    if summary["cure"] == "asset frame":
        print(f"  axis per triangle (the pixels' |N| at the 99.9th percentile: "
              + ", ".join(f"{a} {q:.4f}" for a, q in summary["axis_quantiles"].items()) + ")")
    else:
        print(f"  axis {summary['axis']} (|N| along it at the 99.9th percentile of the "
              f"pixels: " + ", ".join(f"{a} {q:.4f}"
                                      for a, q in summary["axis_quantiles"].items()) + ")")
    print(f"  chose {c.rom_index} ROM of {c.rom_entries} x {c.rom_format} = "
          f"{summary['rom_bits']} bits ({_against(saving)} paper's "
          f"{summary['paper_rom_bits']}), Axyz {c.dot_format}, numerators {c.num_format}")
    print(f"  the picture is at most {summary['unit_levels']:.3f} levels farther from the "
          f"classic one than formula (9)'s (budget {summary['limits']['worst_levels']:g}; "
          f"paper {summary['paper_unit_levels']:.3f}); against the classic picture "
          f"{'identical' if psnr is None else f'PSNR {psnr:.2f} dB'}, worst "
          f"{summary['worst_levels']} levels (paper {_psnr(summary['paper']['psnr_db'])}, "
          f"worst {summary['paper']['worst_levels']} levels)")
    if summary["dsp"] is not None:
        print(f"  {args.target}: {summary['dsp']} DSP, {summary['lut']} LUT")
    print(f"  saved -> {output}")
    return 0


def _against(saving):
    """The ROM's size beside paper's, in words: a saving is "smaller", not "+12%"."""
    if round(saving * 100) == 0:
        return "the same size as"
    return f"{abs(saving):.0%} {'smaller' if saving > 0 else 'larger'} than"


def _psnr(db):
    """A picture's PSNR against the classic one: None is an identical picture."""
    return "identical" if db is None else f"PSNR {db:.2f} dB"
