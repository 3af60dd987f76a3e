#!/usr/bin/env python3
"""Writes the app's fonts, assets/fonts/*.ttf: subsets of egui's two default fonts.

    pip install fonttools        # 4.69.1 made the checked-in files
    python3 scripts/subset-fonts.py

Run by hand when the kept characters should change; the output is checked in, so neither the
build nor CI needs fontTools. It reads Ubuntu-Light.ttf and Hack-Regular.ttf from the cargo
registry's copy of `epaint_default_fonts` 0.37 (what egui's `default_fonts` feature bundles) and
keeps whole Unicode blocks (below), not only the characters the app draws today, so new UI text
keeps working. It then checks that every non-ASCII character of the app's sources (src/ and
crates/h4-core/src/, whose texts the app shows) that the full font has is in the subset, and
lists the ones neither font has. Same input, same bytes out.

pyftsubset's settings, and why:
- hinting (glyf instructions, fpgm, prep, cvt, hdmx, VDMX) is KEPT: egui 0.37 hints by
  default (`TextOptions::font_hinting`), and skrifa runs the font's own TrueType instructions
  when it has them but its autohinter when it has none, which would change how text looks;
- the layout tables keep pyftsubset's default features (kern, liga, locl, ccmp, mark, frac ...,
  which are what harfrust, egui's shaper, applies when no feature is asked for; egui asks for
  none) and drop the optional ones (ss01, salt, sups, tnum ...);
- the .notdef outline is kept, so a character the fonts lack still draws as a box;
- every name record is kept (copyright, trademark, licence), with the family renamed below.

Renamed, as the licences ask of modified fonts (assets/fonts/README.md):
- Ubuntu Light -> "Ubuntu Light derivative H4sim" (Ubuntu Font Licence 1.0, 2(c): a Modified
  Version that is not Substantially Changed keeps the original name with "derivative X");
- Hack -> "Hack derivative H4sim" (a name without "Bitstream" or "Vera", as the Bitstream Vera
  licence asks, that does not claim to be Hack).
egui-icons.ttf (egui's own 3.5 kB subset) is copied unchanged.
"""

import glob
import hashlib
import os
import pathlib
import shutil
import sys

from fontTools import subset
from fontTools.ttLib import TTFont

REPO = pathlib.Path(__file__).resolve().parent.parent
OUT = REPO / "assets" / "fonts"
SOURCES = [REPO / "src", REPO / "crates" / "h4-core" / "src"]
NEW_WORK = "H4sim"

# (first, last, name): the Unicode blocks kept in both fonts.
BLOCKS = [
    (0x0000, 0x007F, "Basic Latin"),
    (0x0080, 0x00FF, "Latin-1 Supplement"),
    (0x0100, 0x017F, "Latin Extended-A"),
    (0x0300, 0x036F, "Combining Diacritical Marks"),
    (0x0370, 0x03FF, "Greek and Coptic"),
    (0x2000, 0x206F, "General Punctuation"),
    (0x2070, 0x209F, "Superscripts and Subscripts"),
    (0x2100, 0x214F, "Letterlike Symbols"),
    (0x2190, 0x21FF, "Arrows"),
    (0x2200, 0x22FF, "Mathematical Operators"),
    (0x2300, 0x23FF, "Miscellaneous Technical"),
    (0x25A0, 0x25FF, "Geometric Shapes"),
    (0xFFFD, 0xFFFD, "the replacement character"),
]

# (source file, output file, new names by name ID). Name IDs not listed keep their text.
FONTS = [
    (
        "Ubuntu-Light.ttf",
        "Ubuntu-Light-subset.ttf",
        {
            1: f"Ubuntu Light derivative {NEW_WORK}",
            3: f"0.83;{NEW_WORK};UbuntuderivativeH4sim-Light",
            4: f"Ubuntu Light derivative {NEW_WORK}",
            6: "UbuntuderivativeH4sim-Light",
            16: f"Ubuntu derivative {NEW_WORK}",
            17: "Light",
        },
    ),
    (
        "Hack-Regular.ttf",
        "Hack-Regular-subset.ttf",
        {
            1: f"Hack derivative {NEW_WORK}",
            3: f"{NEW_WORK}: Hack derivative {NEW_WORK}: 2018",
            4: f"Hack derivative {NEW_WORK} Regular",
            6: "HackderivativeH4sim-Regular",
        },
    ),
]
COPIED = [
    "egui-icons.ttf",
    "egui-icons.txt",
    "emoji-icon-font-mit-license.txt",
    "UFL.txt",
    "Hack-Regular.txt",
]


def registry_fonts() -> pathlib.Path:
    cargo_home = os.environ.get("CARGO_HOME", os.path.expanduser("~/.cargo"))
    found = sorted(glob.glob(f"{cargo_home}/registry/src/*/epaint_default_fonts-0.37.*/fonts"))
    if not found:
        sys.exit(
            "subset-fonts: no epaint_default_fonts 0.37 in the cargo registry "
            "(run `cargo fetch` first)"
        )
    return pathlib.Path(found[-1])


def source_chars() -> set[str]:
    chars = set()
    for root in SOURCES:
        for path in sorted(root.rglob("*.rs")):
            chars.update(c for c in path.read_text(encoding="utf-8") if ord(c) > 0x7F)
    return chars


def subset_font(src: pathlib.Path, dst: pathlib.Path, unicodes: set[int], names: dict[int, str]):
    options = subset.Options()
    options.hinting = True
    options.notdef_outline = True
    options.name_IDs = ["*"]
    options.recalc_timestamp = False
    options.drop_tables += ["TTFA"]  # ttfautohint's settings, informational
    font = subset.load_font(str(src), options)
    subsetter = subset.Subsetter(options)
    subsetter.populate(unicodes=sorted(unicodes))
    subsetter.subset(font)
    version = font["name"].getDebugName(5)
    for record in font["name"].names:
        if record.nameID in names:
            record.string = names[record.nameID]
        elif record.nameID == 5:
            record.string = f"{version}; subset for h4-sim"
    note = (
        f"A subset of {src.name} (from the Rust crate epaint_default_fonts 0.37) for h4-sim, "
        f"made by scripts/subset-fonts.py: not the original font."
    )
    font["name"].setName(note, 10, 3, 1, 0x409)
    subset.save_font(font, str(dst), options)


def main():
    src_dir = registry_fonts()
    OUT.mkdir(parents=True, exist_ok=True)
    wanted = source_chars()
    unicodes = {cp for first, last, _ in BLOCKS for cp in range(first, last + 1)}
    unicodes |= {ord(c) for c in wanted}
    print(f"subset-fonts: from {src_dir}")
    failed = False
    covered_by_any = set()
    for src_name, dst_name, names in FONTS:
        src, dst = src_dir / src_name, OUT / dst_name
        subset_font(src, dst, unicodes, names)
        full = TTFont(str(src)).getBestCmap()
        kept = TTFont(str(dst)).getBestCmap()
        lost = sorted(c for c in wanted if ord(c) in full and ord(c) not in kept)
        if lost:
            failed = True
            print(f"  {dst_name}: LOST source characters {lost}", file=sys.stderr)
        covered_by_any |= {c for c in wanted if ord(c) in kept}
        sha = hashlib.sha256(src.read_bytes()).hexdigest()
        print(
            f"  {src_name} ({src.stat().st_size} B, {len(full)} characters, sha256 {sha[:16]}…)"
            f" -> {dst_name} ({dst.stat().st_size} B, {len(kept)} characters)"
        )
    for name in COPIED:
        shutil.copyfile(src_dir / name, OUT / name)
        print(f"  copied {name}")
    neither = sorted(wanted - covered_by_any)
    print(
        "  in the sources but in neither font (tofu if drawn): "
        + " ".join(f"{c!r} U+{ord(c):04X}" for c in neither)
    )
    if failed:
        sys.exit("subset-fonts: a subset lost characters the app's sources use")


if __name__ == "__main__":
    main()
