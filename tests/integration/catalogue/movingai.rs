//! Bad inputs: MovingAI `.map` and `.scen` files run by `gridnav scen`.
//! Each row writes a small map and scenario file with one fault; the
//! message names the file, the line and what was wrong.

use super::Bad;

const MAP: &str = "type octile\nheight 3\nwidth 4\nmap\n....\n.@@.\n....\n";
const SCEN: &str = "version 1\n0\tm.map\t4\t3\t0\t0\t3\t2\t3.82842712\n";

fn scen(what: &'static str, map: &str, scen: &str, names: &[&'static str]) -> Bad {
    Bad::new(what, &["scen", "m.map", "s.scen"], names)
        .file("m.map", map)
        .file("s.scen", scen)
}

#[expect(clippy::too_many_lines, reason = "a table: one row a line")]
pub fn rows() -> Vec<Bad> {
    let map = |from: &str, to: &str| {
        assert!(MAP.contains(from));
        MAP.replacen(from, to, 1)
    };
    vec![
        // Maps.
        scen(
            "a map of another type",
            &map("octile", "hex"),
            SCEN,
            &["m.map:1", "hex", "octile"],
        ),
        scen(
            "a map with no type",
            &map("type octile\n", ""),
            SCEN,
            &["m.map", "octile"],
        ),
        scen(
            "a height of 0",
            &map("height 3", "height 0"),
            SCEN,
            &["m.map:2", "height", "\"0\""],
        ),
        scen(
            "a width of -4",
            &map("width 4", "width -4"),
            SCEN,
            &["m.map:3", "width", "\"-4\""],
        ),
        scen(
            "a width of 4e9 cells",
            &map("width 4", "width 4000000000"),
            SCEN,
            &["m.map:4", "4000000000 x 3", "25000000 cells"],
        ),
        scen(
            "a width that is no number",
            &map("width 4", "width four"),
            SCEN,
            &["m.map:3", "four"],
        ),
        scen("no map line", &map("map\n", ""), SCEN, &["m.map", "header"]),
        scen(
            "an unknown header line",
            &map("map\n", "colour red\nmap\n"),
            SCEN,
            &["m.map:4", "colour red"],
        ),
        scen(
            "a row too short",
            &map(".@@.", ".@@"),
            SCEN,
            &["m.map:6", "3 characters", "width 4"],
        ),
        scen(
            "a row too long",
            &map(".@@.", ".@@.."),
            SCEN,
            &["m.map:6", "5 characters"],
        ),
        scen(
            "a non-ASCII character, named whole",
            &map(".@@.", ".é@."),
            SCEN,
            &["m.map:6", "column 1", "'é'"],
        ),
        scen(
            "an unknown terrain character",
            &map(".@@.", ".@X."),
            SCEN,
            &["m.map:6", "column 2", "'X'"],
        ),
        scen(
            "a row too many",
            &format!("{MAP}....\n"),
            SCEN,
            &["m.map:8", "more than the header's 3 rows"],
        ),
        scen(
            "a row too few",
            &map("....\n.@@.\n....\n", "....\n.@@.\n"),
            SCEN,
            &["m.map", "2 rows", "height 3"],
        ),
        scen("an empty map file", "", SCEN, &["m.map", "header"]),
        // Scenarios.
        scen(
            "an empty scen file",
            MAP,
            "",
            &["s.scen:1", "no scenario line"],
        ),
        scen(
            "a scen with only a version line",
            MAP,
            "version 1\n",
            &["s.scen:1", "no scenario line"],
        ),
        scen(
            "a scen of version 7",
            MAP,
            "version 7\n",
            &["s.scen:1", "version", "\"7\""],
        ),
        scen(
            "a line of 8 fields",
            MAP,
            "version 1\n0\tm.map\t4\t3\t0\t0\t3\t2\n",
            &["s.scen:2", "8 fields", "expected 9"],
        ),
        scen(
            "a start x that is no number",
            MAP,
            "version 1\n0\tm.map\t4\t3\tx\t0\t3\t2\t3.8\n",
            &["s.scen:2", "start x", "\"x\""],
        ),
        scen(
            "a negative goal y",
            MAP,
            "version 1\n0\tm.map\t4\t3\t0\t0\t3\t-2\t3.8\n",
            &["s.scen:2", "goal y", "\"-2\""],
        ),
        scen(
            "an optimal length of NaN",
            MAP,
            "version 1\n0\tm.map\t4\t3\t0\t0\t3\t2\tnan\n",
            &["s.scen:2", "optimal length", "nan"],
        ),
        scen(
            "a start outside the map",
            MAP,
            "version 1\n0\tm.map\t4\t3\t9\t0\t3\t2\t3.8\n",
            &["s.scen:2", "start", "(9, 0)"],
        ),
        scen(
            "a scen for a map of another size",
            MAP,
            "version 1\n0\tm.map\t5\t3\t0\t0\t3\t2\t3.8\n",
            &["s.scen:2", "5", "4"],
        ),
        Bad::new(
            "a map file that does not exist",
            &["scen", "nope.map", "s.scen"],
            &["nope.map"],
        )
        .file("s.scen", SCEN),
        Bad::new(
            "a scen file that does not exist",
            &["scen", "m.map", "nope.scen"],
            &["nope.scen"],
        )
        .file("m.map", MAP),
        Bad::new(
            "--every 0",
            &["scen", "m.map", "s.scen", "--every", "0"],
            &["every", "0"],
        )
        .file("m.map", MAP)
        .file("s.scen", SCEN),
        Bad::new(
            "an inadmissible scen heuristic is refused",
            &["scen", "m.map", "s.scen", "--heuristic", "octile*1e300"],
            &["heuristic", "0 to 1000"],
        )
        .file("m.map", MAP)
        .file("s.scen", SCEN),
    ]
}
