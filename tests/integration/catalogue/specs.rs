//! Bad inputs: sweep specs (`gridnav sweep --spec`). Each row writes one
//! spec; the message names the spec (or its key), the value and what was
//! expected, and no output folder is made.

use super::Bad;

fn spec(what: &'static str, text: &str, names: &[&'static str]) -> Bad {
    Bad::new(what, &["sweep", "--spec", "s.toml", "--out", "o"], names).file("s.toml", text)
}

#[expect(clippy::too_many_lines, reason = "a table: one row a line")]
pub fn rows() -> Vec<Bad> {
    vec![
        spec("not TOML", "cases = [\n", &["s.toml"]),
        spec("an unknown key", "colour = 3\n", &["s.toml", "colour"]),
        spec(
            "a fraction among the seeds, refused in words",
            "seeds = [1.5]\n",
            &["s.toml", "line 1", "expected a whole number"],
        ),
        spec(
            "an array for the model",
            "model = [\"both\"]\n",
            &["s.toml", "line 1", "is an array, expected text in quotes"],
        ),
        spec(
            "a key of the wrong type",
            "cases = \"fine-A\"\n",
            &["s.toml", "cases"],
        ),
        spec("an empty axis", "planners = []\n", &["planners"]),
        spec("an empty case list", "cases = []\n", &["cases"]),
        spec("an unknown case", "cases = [\"fine-Z\"]\n", &["fine-Z"]),
        spec(
            "an unknown planner",
            "planners = [\"teleport\"]\n",
            &["teleport"],
        ),
        spec(
            "an unknown heuristic",
            "heuristics = [\"psychic\"]\n",
            &["psychic"],
        ),
        spec(
            "a heuristic weight of 1e300",
            "heuristics = [\"octile*1e300\"]\n",
            &["heuristic", "0 to 1000"],
        ),
        spec("an unknown mode", "modes = [\"fly\"]\n", &["fly"]),
        spec(
            "an unknown controller",
            "controllers = [\"pid\"]\n",
            &["pid"],
        ),
        spec("an unknown model", "model = \"quantum\"\n", &["quantum"]),
        spec(
            "an unknown cost model",
            "cost_model = \"free\"\n",
            &["free"],
        ),
        spec(
            "a resolution of 0",
            "resolutions = [0.0]\n",
            &["resolutions", "0"],
        ),
        spec(
            "a resolution of -1",
            "resolutions = [-1.0]\n",
            &["resolution", "-1"],
        ),
        spec(
            "a resolution of NaN",
            "resolutions = [nan]\n",
            &["resolution", "NaN"],
        ),
        spec(
            "a resolution beyond the world",
            "resolutions = [100.0]\n",
            &["resolution", "100"],
        ),
        spec(
            "a resolution too fine for max_cells",
            "resolutions = [0.00001]\n",
            &["cells", "max_cells"],
        ),
        spec(
            "a resolution given twice",
            "resolutions = [0.5, 0.5]\n",
            &["resolutions", "0.5"],
        ),
        spec(
            "an inflation of -1",
            "inflations = [-1.0]\n",
            &["inflation", "-1"],
        ),
        spec(
            "an inflation of 1e9",
            "inflations = [1e9]\n",
            &["inflation", "leaves some cell free"],
        ),
        spec(
            "an inflation of 2^64",
            "inflations = [18446744073709551615]\n",
            &[
                "inflation",
                "1.8446744073709552e19",
                "leaves some cell free",
            ],
        ),
        spec("a gain of -1", "kp_v = [-1.0]\n", &["kp_v", "-1"]),
        spec("a gain of 1e6", "kp_v = [1e6]\n", &["kp_v", "at most 1000"]),
        spec(
            "kp_omega of 0",
            "kp_omega = [0.0]\n",
            &["kp_omega", "never turns"],
        ),
        spec("a gain of NaN", "ki_v = [nan]\n", &["ki_v", "NaN"]),
        spec(
            "a noise that is no noise",
            "noise = [\"loud\"]\n",
            &["noise", "loud"],
        ),
        spec(
            "a negative noise sigma",
            "noise = [\"-1,0\"]\n",
            &["noise", "-1,0"],
        ),
        spec(
            "a physics noise that is no noise",
            "physics_noise = [\"loud\"]\n",
            &["loud"],
        ),
        spec(
            "a physics slip of 5",
            "physics_noise = [\"0,5,0,0,0\"]\n",
            &["physics", "0,5,0,0,0"],
        ),
        spec(
            "an inverted seed range",
            "seeds = \"9..3\"\n",
            &["seeds", "9..3"],
        ),
        spec(
            "a seed range that is no range",
            "seeds = \"1-9\"\n",
            &["seeds", "1-9"],
        ),
        spec(
            "a seed that is a number, not a list",
            "seeds = 7\n",
            &["a range \"A..B\" or a list of seeds"],
        ),
        spec("an empty seed list", "seeds = []\n", &["seeds"]),
        spec("a negative seed", "seeds = [-1]\n", &["s.toml", "seeds"]),
        spec(
            "a seed range of 10^12 runs",
            "seeds = \"1..1000000000000\"\n",
            &["seeds", "1..1000000000000"],
        ),
        spec(
            "more than the most runs",
            "seeds = \"1..900000\"\nresolutions = [1.0, 0.5, 0.25, 0.2, 0.1, 0.05]\nplanners = [\"offline\", \"online\", \"dstar-lite\"]\n",
            &["runs"],
        ),
        Bad::new(
            "a spec that does not exist",
            &["sweep", "--spec", "nope.toml", "--out", "o"],
            &["nope.toml"],
        ),
    ]
}
