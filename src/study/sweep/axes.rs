//! The table of a sweep's keys, [`KEYS`]: each axis (and each setting held
//! for every run) is one entry, with its spec key and flag, how its values
//! are written and parsed, how a value applies to a run query, the
//! `gridnav run` flag that repeats it and how the aggregate groups by it.
//! The spec file, the manifest's command, the sweep's flags, the `command`
//! column, the page's table of axes and the aggregate's groups are made
//! from it (ripgrep's `FLAGS` table is the model).
//!
//! Adding an axis: a field of [`SweepSpec`] and of [`SweepFile`] and an
//! entry here, and its `runs.csv` column (`output/rows/sweep.rs`).

use std::fmt;
use std::fmt::Write as _;

use super::super::{Bodies, RunQuery};
use crate::error::{Error, Result};
use crate::plan::{CostModel, Heuristic, PlannerKind};
use crate::sim::DriveMode;
use crate::world::GridParams;
use crate::world::{ControllerKind, InflationShape, Noise, PhysicsNoise, World};

/// Most runs one sweep may have.
pub const MAX_RUNS: u64 = 10_000_000;

/// The axes of a sweep; every axis has at least one value. `None` in an
/// axis means the world's (or the case's) own value.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSpec {
    /// Case names, in order.
    pub cases: Vec<String>,
    /// Planning resolutions, m (`None`: each case's own grid preset).
    pub resolutions: Vec<Option<f64>>,
    /// Inflation radii, m, each held for every case and resolution (`None`:
    /// the case's own grid preset's, for specs built by hand).
    pub inflations: Vec<Option<f64>>,
    /// The inflation shape held with them.
    pub inflation_shape: InflationShape,
    /// Planners.
    pub planners: Vec<PlannerKind>,
    /// Heuristics (`None`: the cost model's tight one).
    pub heuristics: Vec<Option<Heuristic>>,
    /// Drive modes.
    pub modes: Vec<DriveMode>,
    /// Controllers (`None`: the world's).
    pub controllers: Vec<Option<ControllerKind>>,
    /// Gains `kp_v`, `ki_v`, `kp_omega`, `ki_omega` (`None`: the world's).
    pub gains: [Vec<Option<f64>>; 4],
    /// The kinematic reference's noise (`None`: the world's).
    pub noise: Vec<Option<Noise>>,
    /// The truth's noise (`None`: the world's).
    pub physics_noise: Vec<Option<PhysicsNoise>>,
    /// Seeds.
    pub seeds: SeedList,
    /// Which bodies every run drives.
    pub model: Bodies,
    /// The cost model of every plan.
    pub cost_model: CostModel,
}

/// A sweep as written: a spec file (`--spec`, TOML) or the flags. Every key
/// is optional; a missing one keeps the world's value (one value). The
/// fields are [`KEYS`] in order, and `world`.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepFile {
    /// Case names, or `["all"]` (default).
    pub cases: Option<Vec<String>>,
    /// Planning resolutions, m (default: each case's grid).
    pub resolutions: Option<Vec<f64>>,
    /// Inflation radii, m, each held for every case and resolution
    /// (default: the world's largest preset inflation).
    pub inflations: Option<Vec<f64>>,
    /// The inflation shape, `square` or `disk` (default: that preset's).
    pub inflation_shape: Option<String>,
    /// Planner names (default: offline).
    pub planners: Option<Vec<String>>,
    /// Heuristics (default: the cost model's tight one).
    pub heuristics: Option<Vec<String>>,
    /// Drive modes (default: plan-then-drive).
    pub modes: Option<Vec<String>>,
    /// Controllers, `p`, `pi` or `course-pi` (default: the world's).
    pub controllers: Option<Vec<String>>,
    /// Gain `kp_v` values (default: the world's).
    pub kp_v: Option<Vec<f64>>,
    /// Gain `ki_v` values.
    pub ki_v: Option<Vec<f64>>,
    /// Gain `kp_omega` values.
    pub kp_omega: Option<Vec<f64>>,
    /// Gain `ki_omega` values.
    pub ki_omega: Option<Vec<f64>>,
    /// The reference's noise, as `--noise` takes it (default: the world's).
    pub noise: Option<Vec<String>>,
    /// The truth's noise, as `--physics-noise` takes it (default: the
    /// world's).
    pub physics_noise: Option<Vec<String>>,
    /// Seeds: a range `"A..B"` (both included) or a list (default: 1).
    pub seeds: Option<Seeds>,
    /// `physics`, `kinematic` or `both` (default: both).
    pub model: Option<String>,
    /// `course` or `octile` (default: course).
    pub cost_model: Option<String>,
    /// The world file a spec file names, relative to the spec file (a
    /// spec's own key, none of [`KEYS`]: a sweep folder carries its world
    /// and never writes it here).
    #[serde(default, skip_serializing)]
    pub world: Option<String>,
}

/// How a key's values are written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Form {
    /// Names: a TOML list of strings; on the command line split at the
    /// character.
    Names(char),
    /// Numbers: a TOML list of numbers; split at `,`.
    Numbers,
    /// Seeds: `"A..B"` or a list; on the command line `A..B` or a comma
    /// list.
    Seeds,
    /// One name: a TOML string.
    One,
}

/// A key's values as written (the variant its [`Form`] names).
#[derive(Debug, Clone, PartialEq)]
pub enum Written {
    /// [`Form::Names`].
    Names(Vec<String>),
    /// [`Form::Numbers`].
    Numbers(Vec<f64>),
    /// [`Form::Seeds`].
    Seeds(Seeds),
    /// [`Form::One`].
    One(String),
}

impl Written {
    /// The values as the key's flag takes them (names joined at the
    /// form's separator, numbers at `,`).
    pub fn flag_text(&self, form: Form) -> String {
        let sep = match form {
            Form::Names(c) => c.to_string(),
            _ => ",".into(),
        };
        match self {
            Written::Names(v) => v.join(&sep),
            Written::Numbers(v) => v.iter().map(f64::to_string).collect::<Vec<_>>().join(","),
            Written::Seeds(Seeds::Range(r)) => r.clone(),
            Written::Seeds(Seeds::List(v)) => {
                v.iter().map(u64::to_string).collect::<Vec<_>>().join(",")
            }
            Written::One(s) => s.clone(),
        }
    }
}

/// How `aggregate.csv` groups runs by an axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Group {
    /// Not at all (the seeds: each group's runs span them).
    Not,
    /// In a column of its own, named as the axis's column (`all` where
    /// it does not vary).
    Own,
    /// As part of the named axis's column, its value after that axis's
    /// (the gains in `controller`).
    Joins(&'static str),
}

/// A run query being built from a point's values, the case first.
#[derive(Debug)]
pub struct Draft {
    /// The query so far.
    pub query: RunQuery,
    /// The case's own grid preset's parameters (a query on other
    /// parameters is on a `custom` grid).
    preset: GridParams,
}

/// The part of a key that is an axis: one value a run.
#[derive(Debug, Clone, Copy)]
pub struct AxisPart {
    /// The run's column in `runs.csv` and the aggregate's; the axis's
    /// name.
    pub column: &'static str,
    /// How many values.
    pub len: fn(&SweepSpec) -> usize,
    /// Value `i` as an error names it.
    pub text: fn(&SweepSpec, usize) -> String,
    /// Applies value `i` to the draft.
    pub apply: fn(&SweepSpec, usize, &mut Draft) -> Result<()>,
    /// How the aggregate groups by it.
    pub group: Group,
    /// The words around a value in a figure's series label (`inflation`,
    /// `m`), or none.
    pub label: (&'static str, &'static str),
}

/// The `gridnav run` flag that repeats a key's value.
#[derive(Debug, Clone, Copy)]
pub struct RunFlag {
    /// Its place on the command line (`run --help`'s order).
    pub rank: u8,
    /// The flag, without `--`.
    pub flag: &'static str,
    /// Its value for a query (`None`: the flag is left out).
    pub value: fn(&RunQuery) -> Option<String>,
}

/// A key's values as the sweep page's table shows them.
pub type PageText = fn(&SweepSpec) -> String;

/// One key of a sweep: an axis or a setting held for every run.
#[derive(Debug, Clone, Copy)]
pub struct Key {
    /// The spec key; the sweep's flag is it with `-` for `_`.
    pub key: &'static str,
    /// The flag's value name in `--help`.
    pub value_name: &'static str,
    /// The flag's help.
    pub help: &'static str,
    /// How its values are written.
    pub form: Form,
    /// The key's values in a spec file.
    pub get: fn(&SweepFile) -> Option<Written>,
    /// Sets them (a value of another form is ignored).
    pub put: fn(&mut SweepFile, Written),
    /// Reads them onto the spec (the defaults where the key is absent).
    pub resolve: fn(&SweepFile, &World, &mut SweepSpec) -> Result<()>,
    /// The sweep page's row: its label and the values as a reader reads
    /// them (`None`: no row).
    pub page: Option<(&'static str, PageText)>,
    /// The run flag that repeats a value.
    pub run: Option<RunFlag>,
    /// The axis part (`None`: a setting).
    pub axis: Option<AxisPart>,
}

impl Key {
    /// The sweep's flag, without `--`.
    pub fn flag(&self) -> String {
        self.key.replace('_', "-")
    }
}

/// A field of [`SweepFile`] as a key's `get` and `put`.
macro_rules! field {
    ($f:ident, $variant:ident) => {
        (
            |s: &SweepFile| s.$f.clone().map(Written::$variant),
            |s: &mut SweepFile, w: Written| {
                if let Written::$variant(v) = w {
                    s.$f = Some(v);
                }
            },
        )
    };
}

/// A gain axis: column, help, its index in [`SweepSpec::gains`], its
/// [`SweepFile`] field and run rank.
macro_rules! gain {
    ($name:literal, $help:literal, $k:literal, $f:ident, $rank:literal) => {{
        let (get, put) = field!($f, Numbers);
        Key {
            key: $name,
            value_name: "K,K",
            help: concat!($help, ": the values to sweep (default: the world's)"),
            form: Form::Numbers,
            get,
            put,
            resolve: |f, _, s| {
                s.gains[$k] = numbers($name, f.$f.as_deref())?;
                Ok(())
            },
            page: Some(($name, |s| values(&s.gains[$k], "", "the world's"))),
            run: Some(RunFlag {
                rank: $rank,
                flag: "",
                value: |q| Some(gains_of(q)[$k].to_string()),
            }),
            axis: Some(AxisPart {
                column: $name,
                len: |s| s.gains[$k].len(),
                text: |s, i| optional(s.gains[$k][i], "the world's value"),
                apply: |s, i, d| {
                    if let Some(v) = s.gains[$k][i] {
                        *gain_slot(&mut d.query, $k) = v;
                    }
                    Ok(())
                },
                group: Group::Joins("controller"),
                label: ("", ""),
            }),
        }
    }};
}

/// The gains of `q` in [`SweepSpec::gains`] order.
fn gains_of(q: &RunQuery) -> [f64; 4] {
    let c = &q.control;
    [c.kp_v, c.ki_v, c.kp_omega, c.ki_omega]
}

/// Gain `k` of `q` ([`SweepSpec::gains`] order).
fn gain_slot(q: &mut RunQuery, k: usize) -> &mut f64 {
    let c = &mut q.control;
    match k {
        0 => &mut c.kp_v,
        1 => &mut c.ki_v,
        2 => &mut c.kp_omega,
        _ => &mut c.ki_omega,
    }
}

/// `x` shown, or `none` for the default.
fn optional<T: fmt::Display>(x: Option<T>, none: &str) -> String {
    x.map_or_else(|| none.to_string(), |x| x.to_string())
}

/// The value of the run flag when the query is on a custom grid (the
/// grid's parameters are repeated then, and only then).
fn on_custom(q: &RunQuery, value: impl FnOnce(&RunQuery) -> String) -> Option<String> {
    (q.plan.grid == "custom").then(|| value(q))
}

/// The sweep's keys in order: a spec file's and `sweep --help`'s. The
/// axes among them are in index order (the seed fastest).
pub static KEYS: [Key; 17] = [
    {
        let (get, put) = field!(cases, Names);
        Key {
            key: "cases",
            value_name: "A,B",
            help: "Cases: `all` (default) or names, comma separated",
            form: Form::Names(','),
            get,
            put,
            resolve: |f, w, s| {
                s.cases = match &f.cases {
                    Some(list) if list.len() == 1 && list[0] == "all" => all_cases(w)?,
                    None => all_cases(w)?,
                    Some(_) => each("cases", f.cases.as_deref(), Vec::new(), |c| {
                        w.case(c).map(|c| c.name.clone())
                    })?,
                };
                Ok(())
            },
            page: Some(("cases", |s| s.cases.join(", "))),
            run: Some(RunFlag {
                rank: 0,
                flag: "case",
                value: |q| Some(q.plan.case.clone()),
            }),
            axis: Some(AxisPart {
                column: "case",
                len: |s| s.cases.len(),
                text: |s, i| s.cases[i].clone(),
                // The draft starts from the case (see SweepSpec::query).
                apply: |_, _, _| Ok(()),
                group: Group::Own,
                label: ("", ""),
            }),
        }
    },
    {
        let (get, put) = field!(resolutions, Numbers);
        Key {
            key: "resolutions",
            value_name: "M,M",
            help: "Planning resolutions, m (default: each case's own grid)",
            form: Form::Numbers,
            get,
            put,
            resolve: |f, _, s| {
                s.resolutions = numbers("resolutions", f.resolutions.as_deref())?;
                Ok(())
            },
            page: Some(("resolutions", |s| {
                values(&s.resolutions, " m", "each case's grid preset")
            })),
            run: Some(RunFlag {
                rank: 1,
                flag: "resolution",
                value: |q| on_custom(q, |q| q.plan.params.resolution.to_string()),
            }),
            axis: Some(AxisPart {
                column: "resolution",
                len: |s| s.resolutions.len(),
                text: |s, i| optional(s.resolutions[i], "the case's grid"),
                apply: |s, i, d| {
                    if let Some(r) = s.resolutions[i] {
                        d.query.plan.params.resolution = r;
                    }
                    Ok(())
                },
                // The aggregate's first column, always.
                group: Group::Not,
                label: ("", ""),
            }),
        }
    },
    {
        let (get, put) = field!(inflations, Numbers);
        Key {
            key: "inflations",
            value_name: "M,M",
            help: "Inflation radii, m, each held for every case and resolution (default: the world's largest preset inflation; ds1: 0.3)",
            form: Form::Numbers,
            get,
            put,
            resolve: |f, w, s| {
                // The planning margin is held in metres: one inflation for
                // every case and resolution, by default the world's largest.
                s.inflations = match f.inflations.as_deref() {
                    None => vec![Some(widest(w).inflation)],
                    given => numbers("inflations", given)?,
                };
                Ok(())
            },
            page: Some(("inflations", |s| {
                values(&s.inflations, " m", "each case's grid preset's")
            })),
            run: Some(RunFlag {
                rank: 2,
                flag: "inflation",
                value: |q| on_custom(q, |q| q.plan.params.inflation.to_string()),
            }),
            axis: Some(AxisPart {
                column: "inflation",
                len: |s| s.inflations.len(),
                text: |s, i| optional(s.inflations[i], "the case's grid's"),
                apply: |s, i, d| {
                    if let Some(v) = s.inflations[i] {
                        d.query.plan.params.inflation = v;
                        d.query.plan.params.inflation_shape = s.inflation_shape;
                    }
                    Ok(())
                },
                group: Group::Own,
                label: ("inflation ", " m"),
            }),
        }
    },
    {
        let (get, put) = field!(inflation_shape, One);
        Key {
            key: "inflation_shape",
            value_name: "SHAPE",
            help: "The inflation shape held with them, `square` or `disk` (default: that preset's)",
            form: Form::One,
            get,
            put,
            resolve: |f, w, s| {
                s.inflation_shape = match &f.inflation_shape {
                    Some(v) => v.parse()?,
                    None => widest(w).inflation_shape,
                };
                Ok(())
            },
            page: None,
            run: Some(RunFlag {
                rank: 3,
                flag: "inflation-shape",
                value: |q| on_custom(q, |q| q.plan.params.inflation_shape.to_string()),
            }),
            axis: None,
        }
    },
    {
        let (get, put) = field!(planners, Names);
        Key {
            key: "planners",
            value_name: "P,P",
            help: "Planners (default: offline; jps needs --cost-model octile)",
            form: Form::Names(','),
            get,
            put,
            resolve: |f, _, s| {
                s.planners = each(
                    "planners",
                    f.planners.as_deref(),
                    vec![PlannerKind::Offline],
                    str::parse,
                )?;
                Ok(())
            },
            page: Some(("planners", |s| joined(&s.planners))),
            run: Some(RunFlag {
                rank: 5,
                flag: "planner",
                value: |q| Some(q.plan.planner.to_string()),
            }),
            axis: Some(AxisPart {
                column: "planner",
                len: |s| s.planners.len(),
                text: |s, i| s.planners[i].to_string(),
                apply: |s, i, d| {
                    // Set for real (with what it implies for the
                    // heuristic) when the draft is done.
                    d.query.plan.planner = s.planners[i];
                    Ok(())
                },
                group: Group::Own,
                label: ("", ""),
            }),
        }
    },
    {
        let (get, put) = field!(heuristics, Names);
        Key {
            key: "heuristics",
            value_name: "H,H",
            help: "Heuristics (default: the cost model's tight one)",
            form: Form::Names(','),
            get,
            put,
            resolve: |f, _, s| {
                s.heuristics = each("heuristics", f.heuristics.as_deref(), vec![None], |h| {
                    h.parse().map(Some)
                })?;
                Ok(())
            },
            page: Some(("heuristics", |s| {
                values(&s.heuristics, "", "the cost model's tight one")
            })),
            run: Some(RunFlag {
                rank: 6,
                flag: "heuristic",
                value: |q| Some(super::shell_word(&q.plan.heuristic.to_string())),
            }),
            axis: Some(AxisPart {
                column: "heuristic",
                len: |s| s.heuristics.len(),
                text: |s, i| optional(s.heuristics[i], "the default"),
                apply: |s, i, d| {
                    if let Some(h) = s.heuristics[i] {
                        d.query.plan.heuristic = h;
                    }
                    Ok(())
                },
                group: Group::Own,
                label: ("", ""),
            }),
        }
    },
    {
        let (get, put) = field!(modes, Names);
        Key {
            key: "modes",
            value_name: "M,M",
            help: "Drive modes (default: plan-then-drive)",
            form: Form::Names(','),
            get,
            put,
            resolve: |f, _, s| {
                s.modes = each(
                    "modes",
                    f.modes.as_deref(),
                    vec![DriveMode::PlanThenDrive],
                    str::parse,
                )?;
                Ok(())
            },
            page: Some(("modes", |s| joined(&s.modes))),
            run: Some(RunFlag {
                rank: 7,
                flag: "mode",
                value: |q| Some(q.mode.to_string()),
            }),
            axis: Some(AxisPart {
                column: "mode",
                len: |s| s.modes.len(),
                text: |s, i| s.modes[i].to_string(),
                apply: |s, i, d| {
                    d.query.mode = s.modes[i];
                    Ok(())
                },
                group: Group::Own,
                label: ("", ""),
            }),
        }
    },
    {
        let (get, put) = field!(controllers, Names);
        Key {
            key: "controllers",
            value_name: "C,C",
            help: "Controllers: p, pi and/or course-pi (default: the world's)",
            form: Form::Names(','),
            get,
            put,
            resolve: |f, _, s| {
                s.controllers = each("controllers", f.controllers.as_deref(), vec![None], |c| {
                    c.parse().map(Some)
                })?;
                Ok(())
            },
            page: Some(("controllers", |s| values(&s.controllers, "", "the world's"))),
            run: Some(RunFlag {
                rank: 8,
                flag: "controller",
                value: |q| Some(q.control.kind.to_string()),
            }),
            axis: Some(AxisPart {
                column: "controller",
                len: |s| s.controllers.len(),
                text: |s, i| optional(s.controllers[i], "the default"),
                apply: |s, i, d| {
                    if let Some(k) = s.controllers[i] {
                        d.query.control.kind = k;
                    }
                    Ok(())
                },
                group: Group::Own,
                label: ("", ""),
            }),
        }
    },
    gain!("kp_v", "Proportional gain on distance, 1/s", 0, kp_v, 9),
    gain!("ki_v", "Integral gain on distance, 1/s^2", 1, ki_v, 10),
    gain!(
        "kp_omega",
        "Proportional gain on heading error, 1/s",
        2,
        kp_omega,
        11
    ),
    gain!(
        "ki_omega",
        "Integral gain on heading error, 1/s^2",
        3,
        ki_omega,
        12
    ),
    {
        let (get, put) = field!(noise, Names);
        Key {
            key: "noise",
            value_name: "N;N",
            help: "The reference's noise values, `;` separated (each as `run --noise` takes it; default: the world's)",
            form: Form::Names(';'),
            get,
            put,
            resolve: |f, _, s| {
                s.noise = each("noise", f.noise.as_deref(), vec![None], |n| {
                    Noise::parse(n, "noise").map(Some)
                })?;
                Ok(())
            },
            page: Some(("noise", |s| values(&s.noise, "", "the world's"))),
            run: Some(RunFlag {
                rank: 13,
                flag: "noise",
                value: |q| Some(q.noise.to_string()),
            }),
            axis: Some(AxisPart {
                column: "noise",
                len: |s| s.noise.len(),
                text: |s, i| format!("{:?}", s.noise[i]),
                apply: |s, i, d| {
                    if let Some(n) = s.noise[i] {
                        d.query.noise = n;
                    }
                    Ok(())
                },
                group: Group::Own,
                label: ("noise ", ""),
            }),
        }
    },
    {
        let (get, put) = field!(physics_noise, Names);
        Key {
            key: "physics_noise",
            value_name: "N;N",
            help: "The truth's noise values, `;` separated (each as `run --physics-noise` takes it; default: the world's)",
            form: Form::Names(';'),
            get,
            put,
            resolve: |f, _, s| {
                s.physics_noise = each(
                    "physics_noise",
                    f.physics_noise.as_deref(),
                    vec![None],
                    |n| PhysicsNoise::parse(n, "physics_noise").map(Some),
                )?;
                Ok(())
            },
            page: Some(("physics noise", |s| {
                values(&s.physics_noise, "", "the world's")
            })),
            run: Some(RunFlag {
                rank: 14,
                flag: "physics-noise",
                value: |q| Some(q.physics.noise.to_string()),
            }),
            axis: Some(AxisPart {
                column: "physics_noise",
                len: |s| s.physics_noise.len(),
                text: |s, i| format!("{:?}", s.physics_noise[i]),
                apply: |s, i, d| {
                    if let Some(n) = s.physics_noise[i] {
                        d.query.physics.noise = n;
                    }
                    Ok(())
                },
                group: Group::Own,
                label: ("physics noise ", ""),
            }),
        }
    },
    {
        let (get, put) = field!(seeds, Seeds);
        Key {
            key: "seeds",
            value_name: "A..B",
            help: "Seeds: `A..B` (both included) or a comma list (default: 1)",
            form: Form::Seeds,
            get,
            put,
            resolve: |f, _, s| {
                s.seeds = match &f.seeds {
                    Some(v) => v.values()?,
                    None => SeedList::List(vec![1]),
                };
                if s.seeds.is_empty() {
                    return Err(Error::argument(
                        "sweep seeds",
                        "an empty list",
                        "at least one seed",
                    ));
                }
                Ok(())
            },
            page: Some(("seeds", |s| seeds_text(&s.seeds))),
            run: Some(RunFlag {
                rank: 15,
                flag: "seed",
                value: |q| Some(q.seed.to_string()),
            }),
            axis: Some(AxisPart {
                column: "seed",
                len: |s| s.seeds.len(),
                text: |s, i| s.seeds.get(i).to_string(),
                apply: |s, i, d| {
                    d.query.seed = s.seeds.get(i);
                    Ok(())
                },
                group: Group::Not,
                label: ("", ""),
            }),
        }
    },
    {
        let (get, put) = field!(model, One);
        Key {
            key: "model",
            value_name: "MODEL",
            help: "Bodies: physics, kinematic or both (default: both)",
            form: Form::One,
            get,
            put,
            resolve: |f, _, s| {
                s.model = match &f.model {
                    Some(v) => v.parse()?,
                    None => Bodies::Both,
                };
                Ok(())
            },
            page: Some(("model", |s| s.model.to_string())),
            run: Some(RunFlag {
                rank: 16,
                flag: "model",
                value: |q| Some(q.model.to_string()),
            }),
            axis: None,
        }
    },
    {
        let (get, put) = field!(cost_model, One);
        Key {
            key: "cost_model",
            value_name: "MODEL",
            help: "Cost model: course (default) or octile",
            form: Form::One,
            get,
            put,
            resolve: |f, _, s| {
                s.cost_model = match &f.cost_model {
                    Some(v) => v.parse()?,
                    None => CostModel::Course,
                };
                Ok(())
            },
            page: Some(("cost model", |s| s.cost_model.to_string())),
            run: Some(RunFlag {
                rank: 4,
                flag: "cost-model",
                value: |q| Some(q.plan.model.to_string()),
            }),
            axis: None,
        }
    },
];

/// The axes among [`KEYS`], in index order (the seed fastest).
pub fn axes() -> impl Iterator<Item = &'static AxisPart> {
    KEYS.iter().filter_map(|k| k.axis.as_ref())
}

/// How many axes.
pub const AXIS_COUNT: usize = 14;

/// The position of the axis whose column is `column` in [`axes`].
fn axis_index(column: &str) -> Option<usize> {
    axes().position(|a| a.column == column)
}

/// Every case of `world`, in order.
/// The world's cases, all of them.
///
/// # Errors
/// [`Error::Argument`] for a world without cases (a map given as the
/// world has none): a sweep runs cases.
fn all_cases(world: &World) -> Result<Vec<String>> {
    if world.cases.is_empty() {
        return Err(Error::argument(
            "sweep cases",
            format!("world {} with no cases", world.name),
            "a world with [[cases]] (a sweep runs a world's cases: wrap a map in a world file with [map] and [[cases]])",
        ));
    }
    Ok(world.cases.iter().map(|c| c.name.clone()).collect())
}

/// The grid preset of `world` with the largest inflation (the default
/// margin held for every case and resolution).
fn widest(world: &World) -> GridParams {
    world
        .grids
        .iter()
        .map(|g| g.params)
        .reduce(|a, b| if b.inflation > a.inflation { b } else { a })
        .unwrap_or_default()
}

/// Names as the page lists them.
fn joined<T: fmt::Display>(v: &[T]) -> String {
    v.iter()
        .map(ToString::to_string)
        .collect::<Vec<_>>()
        .join(", ")
}

/// Seeds as a reader reads them: `1 to 20` when more than two and
/// consecutive, else a list.
pub fn seeds_text(seeds: &SeedList) -> String {
    let n = seeds.len();
    let consecutive = match seeds {
        SeedList::Range { .. } => true,
        SeedList::List(v) => v.windows(2).all(|w| w[1] == w[0] + 1),
    };
    if n > 2 && consecutive {
        format!("{} to {} ({n} seeds)", seeds.get(0), seeds.get(n - 1))
    } else {
        (0..n)
            .map(|i| seeds.get(i).to_string())
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// A sweep's seeds: a range, held as its ends (a sweep of ten million
/// seeds lists none of them), or a list.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SeedList {
    /// `first`, `first + 1`, ..., `count` seeds.
    Range {
        /// The first seed.
        first: u64,
        /// How many.
        count: usize,
    },
    /// The seeds, in order.
    List(Vec<u64>),
}

impl SeedList {
    /// How many seeds.
    pub fn len(&self) -> usize {
        match self {
            SeedList::Range { count, .. } => *count,
            SeedList::List(v) => v.len(),
        }
    }

    /// Whether there is none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Seed `i` (< [`SeedList::len`]).
    pub fn get(&self, i: usize) -> u64 {
        match self {
            SeedList::Range { first, .. } => first + i as u64,
            SeedList::List(v) => v[i],
        }
    }
}

/// `values` joined, or `fallback` when the axis keeps the world's value.
fn values<T: fmt::Display>(v: &[Option<T>], unit: &str, fallback: &str) -> String {
    if v.iter().all(Option::is_none) {
        return fallback.into();
    }
    v.iter()
        .map(|x| {
            x.as_ref()
                .map_or_else(|| fallback.to_string(), |x| format!("{x}{unit}"))
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// One run of a sweep: its index and the index of its value on each axis
/// ([`axes`] order).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SweepPoint {
    /// Index in the sweep's order, from 0.
    pub index: u64,
    /// The value of each axis.
    pub digits: [usize; AXIS_COUNT],
}

impl Draft {
    /// The query of `case` on its own grid preset under `model`, before the
    /// axes apply.
    ///
    /// # Errors
    /// As [`RunQuery::for_case`].
    fn new(world: &World, case: &str, model: CostModel) -> Result<Draft> {
        let mut query = RunQuery::for_case(world, case, None)?;
        query.plan.model = model;
        query.plan.heuristic = model.default_heuristic();
        Ok(Draft {
            preset: query.plan.params,
            query,
        })
    }
}

impl SweepSpec {
    /// The spec of no axis values (each key's `resolve` fills its own).
    fn empty() -> SweepSpec {
        SweepSpec {
            cases: Vec::new(),
            resolutions: Vec::new(),
            inflations: Vec::new(),
            inflation_shape: InflationShape::default(),
            planners: Vec::new(),
            heuristics: Vec::new(),
            modes: Vec::new(),
            controllers: Vec::new(),
            gains: [Vec::new(), Vec::new(), Vec::new(), Vec::new()],
            noise: Vec::new(),
            physics_noise: Vec::new(),
            seeds: SeedList::List(Vec::new()),
            model: Bodies::Both,
            cost_model: CostModel::Course,
        }
    }

    /// The sizes of the axes in index order, the seed last (fastest).
    fn radices(&self) -> [usize; AXIS_COUNT] {
        let mut r = [0; AXIS_COUNT];
        for (slot, a) in r.iter_mut().zip(axes()) {
            *slot = (a.len)(self);
        }
        r
    }

    /// How many runs.
    pub fn len(&self) -> u64 {
        self.radices()
            .iter()
            .fold(1u64, |n, &r| n.saturating_mul(r as u64))
    }

    /// Whether the sweep has no run (an axis is empty).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Whether the axis whose column is `column` has more than one value
    /// (the aggregate groups by those).
    pub fn varies(&self, column: &str) -> bool {
        axis_index(column).is_some_and(|i| self.radices()[i] > 1)
    }

    /// Checks the axes against `world`: none empty, every case known,
    /// resolutions and inflations in their domains, the run count bounded,
    /// and every run's query valid (the first of each case and resolution
    /// is built).
    ///
    /// # Errors
    /// [`Error::Argument`] naming the axis; the query's own errors.
    pub fn validate(&self, world: &World) -> Result<()> {
        for (key, a) in KEYS.iter().filter_map(|k| Some((k.key, k.axis?))) {
            if (a.len)(self) == 0 {
                return Err(Error::argument(
                    format!("sweep {key}"),
                    "an empty list",
                    "at least one value",
                ));
            }
        }
        if let Some(p) = self.planners.iter().find(|p| !p.supports(self.cost_model)) {
            return Err(Error::argument(
                "sweep planners (--planners, the spec's planners)",
                format!("{p} with cost model {}", self.cost_model),
                format!(
                    "planners for the {} cost model, or cost model octile (--cost-model octile): {p}'s pruning rules assume octile costs (diagonals √2, no corner cutting)",
                    self.cost_model
                ),
            ));
        }
        // Such a planner replaces the heuristic with the tight one: more
        // than one would repeat its runs, and the aggregate count each.
        if let (Some(p), true) = (
            self.planners.iter().find(|p| p.fixes_heuristic()),
            self.heuristics.len() > 1,
        ) {
            return Err(Error::argument(
                "sweep heuristics (--heuristics, the spec's heuristics)",
                format!("{} values with planner {p}", self.heuristics.len()),
                format!(
                    "one heuristic beside {p}, which always plans with the cost model's tight heuristic ({}): its runs would repeat, and the aggregate count them twice; sweep the heuristics over the other planners, {p} in a sweep of its own",
                    self.cost_model.default_heuristic()
                ),
            ));
        }
        for c in &self.cases {
            world.case(c)?;
        }
        let extent = world.bounds.width().max(world.bounds.height());
        for r in self.resolutions.iter().flatten() {
            if !(r.is_finite() && *r > 0.0 && *r <= extent) {
                return Err(Error::argument(
                    "sweep resolutions",
                    r,
                    format!("cell sizes > 0 m and at most the world's extent ({extent} m)"),
                ));
            }
        }
        let n = self.len();
        if n > MAX_RUNS {
            return Err(Error::argument(
                "sweep size",
                format!("{n} runs"),
                format!("at most {MAX_RUNS} runs (fewer values on some axis)"),
            ));
        }
        self.check_distinct()?;
        for i in self.inflations.iter().flatten() {
            if !(i.is_finite() && *i >= 0.0) {
                return Err(Error::argument("sweep inflations", i, "radii >= 0 m"));
            }
        }
        self.check_grids(world)
    }

    /// Builds every distinct (case, resolution, inflation)'s grid once, so
    /// that a bad combination fails before any run, and checks its events
    /// and each planner's memory on it.
    fn check_grids(&self, world: &World) -> Result<()> {
        let at = |c| axis_index(c).unwrap_or(0);
        let (case, res, infl) = (at("case"), at("resolution"), at("inflation"));
        for i in 0..self.cases.len() {
            for j in 0..self.resolutions.len() {
                for k in 0..self.inflations.len() {
                    let mut p = self.point(0);
                    (p.digits[case], p.digits[res], p.digits[infl]) = (i, j, k);
                    let mut q = self.query(world, &p)?;
                    crate::grid::OccupancyGrid::from_world(world, &q.plan.params)?;
                    super::super::plan::check_events(world, &q.plan, q.control.period)?;
                    for &planner in &self.planners {
                        q.plan.planner = planner;
                        super::super::plan::check_memory(world, &q.plan)?;
                    }
                }
            }
        }
        Ok(())
    }

    /// Checks that no axis gives a value twice (its runs would count
    /// twice).
    fn check_distinct(&self) -> Result<()> {
        for (key, a) in KEYS.iter().filter_map(|k| Some((k.key, k.axis?))) {
            if key == "seeds" && matches!(self.seeds, SeedList::Range { .. }) {
                // Distinct by construction (and maybe ten million).
                continue;
            }
            // A set, not a scan per value: an axis may hold a million seeds.
            let n = (a.len)(self);
            let mut seen = std::collections::HashSet::with_capacity(n);
            for i in 0..n {
                let t = (a.text)(self, i);
                if !seen.insert(t.clone()) {
                    return Err(Error::argument(
                        format!("sweep {key}"),
                        t,
                        "each value once",
                    ));
                }
            }
        }
        Ok(())
    }

    /// The run at `index` (< [`SweepSpec::len`]).
    pub fn point(&self, index: u64) -> SweepPoint {
        let r = self.radices();
        let mut digits = [0usize; AXIS_COUNT];
        let mut rest = index;
        for k in (0..AXIS_COUNT).rev() {
            let n = r[k].max(1) as u64;
            digits[k] = (rest % n) as usize;
            rest /= n;
        }
        SweepPoint { index, digits }
    }

    /// The case of `p`.
    pub fn case_of(&self, p: &SweepPoint) -> &str {
        &self.cases[p.digits[0]]
    }

    /// One warning for each held inflation below the robot's radius (see
    /// [`World::margin_warning`]), naming the resolutions it is swept at
    /// (each case's own grid's where the axis keeps them).
    pub fn margin_warnings(&self, world: &World) -> Vec<String> {
        let mut resolutions: Vec<f64> = Vec::new();
        for r in &self.resolutions {
            match r {
                Some(r) => resolutions.push(*r),
                None => resolutions.extend(self.cases.iter().filter_map(|c| {
                    let case = world.case(c).ok()?;
                    Some(world.grid(&case.grid).ok()?.params.resolution)
                })),
            }
        }
        resolutions.sort_by(|a, b| b.total_cmp(a));
        resolutions.dedup();
        self.inflations
            .iter()
            .flatten()
            .filter_map(|&i| world.margin_warning("of the sweep", &resolutions, i))
            .collect()
    }

    /// The run query of `p` on `world`: the case's query with each axis's
    /// value applied in order, on a `custom` grid where the grid's values
    /// are not the case's preset's.
    ///
    /// # Errors
    /// As [`RunQuery::for_case`] and the controller's validation.
    pub fn query(&self, world: &World, p: &SweepPoint) -> Result<RunQuery> {
        let mut d = Draft::new(world, self.case_of(p), self.cost_model)?;
        for (a, &i) in axes().zip(&p.digits) {
            (a.apply)(self, i, &mut d)?;
        }
        let mut q = d.query;
        if q.plan.params != d.preset {
            q.plan.grid = "custom".into();
        }
        // What the planner implies for the heuristic, now both are set.
        let planner = q.plan.planner;
        q.plan.set_planner(planner);
        q.control.validate()?;
        q.model = self.model;
        Ok(q)
    }

    /// The `gridnav` command line that runs `q` alone (`world` is the
    /// `--world` argument as given, `None` for the embedded ds1): each
    /// key's run flag, in `run --help`'s order.
    pub fn command(&self, world: Option<&str>, q: &RunQuery) -> String {
        let mut s = String::from("gridnav");
        if let Some(w) = world {
            let _ = write!(s, " --world {}", super::shell_word(w));
        }
        s.push_str(" run");
        let mut flags: Vec<(&Key, RunFlag)> =
            KEYS.iter().filter_map(|k| Some((k, k.run?))).collect();
        flags.sort_by_key(|(_, f)| f.rank);
        for (k, f) in flags {
            if let Some(v) = (f.value)(q) {
                let flag = if f.flag.is_empty() {
                    k.flag()
                } else {
                    f.flag.to_string()
                };
                let _ = write!(s, " --{flag} {v}");
            }
        }
        s
    }
}

impl SweepPoint {
    /// The index of its value on the axis whose column is `column` (0 for
    /// no such axis).
    pub fn digit(&self, column: &str) -> usize {
        axis_index(column).map_or(0, |k| self.digits[k])
    }
}

impl fmt::Display for SweepPoint {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "run {}", self.index)
    }
}

/// Seeds as written: a range `"A..B"` or a list.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(untagged)]
pub enum Seeds {
    /// `"A..B"`, both ends included.
    Range(String),
    /// The seeds themselves.
    List(Vec<u64>),
}

impl<'de> serde::Deserialize<'de> for Seeds {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Seeds, D::Error> {
        struct Visit;
        impl<'de> serde::de::Visitor<'de> for Visit {
            type Value = Seeds;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a range \"A..B\" or a list of seeds such as [1, 2, 3]")
            }
            fn visit_str<E: serde::de::Error>(self, s: &str) -> std::result::Result<Seeds, E> {
                Ok(Seeds::Range(s.to_string()))
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                mut seq: A,
            ) -> std::result::Result<Seeds, A::Error> {
                let mut v = Vec::new();
                while let Some(x) = seq.next_element::<u64>()? {
                    v.push(x);
                }
                Ok(Seeds::List(v))
            }
        }
        d.deserialize_any(Visit)
    }
}

impl Seeds {
    /// Seeds as a flag gives them: `A..B`, or a comma list.
    ///
    /// # Errors
    /// [`Error::Argument`] for a list item that is no seed.
    pub fn parse(s: &str) -> Result<Seeds> {
        if s.contains("..") {
            return Ok(Seeds::Range(s.to_string()));
        }
        s.split(',')
            .map(|x| x.trim().parse::<u64>())
            .collect::<std::result::Result<Vec<_>, _>>()
            .map(Seeds::List)
            .map_err(|_| Error::argument("seeds", s, "A..B or a comma list of seeds"))
    }

    /// The seeds, in order.
    ///
    /// # Errors
    /// [`Error::Argument`] for a malformed or inverted range, or an empty
    /// one.
    pub fn values(&self) -> Result<SeedList> {
        let bad = |s: &str| {
            Error::argument(
                "sweep seeds",
                s,
                format!(
                    "a range A..B (A <= B, both included, fewer than {MAX_RUNS} seeds) or a list of seeds"
                ),
            )
        };
        match self {
            Seeds::List(v) => Ok(SeedList::List(v.clone())),
            Seeds::Range(s) => {
                let (a, b) = s.split_once("..").ok_or_else(|| bad(s))?;
                let a: u64 = a.trim().parse().map_err(|_| bad(s))?;
                let b: u64 = b.trim().parse().map_err(|_| bad(s))?;
                if a > b || b - a >= MAX_RUNS {
                    return Err(bad(s));
                }
                Ok(SeedList::Range {
                    first: a,
                    count: usize::try_from(b - a + 1).map_err(|_| bad(s))?,
                })
            }
        }
    }
}

/// The values of a list key: `default` when the key is absent, an error
/// naming the key for an empty list or a value `parse` refuses.
fn each<T>(
    key: &str,
    v: Option<&[String]>,
    default: Vec<T>,
    parse: impl Fn(&str) -> Result<T>,
) -> Result<Vec<T>> {
    match v {
        None => Ok(default),
        Some([]) => Err(Error::argument(
            format!("sweep {key}"),
            "an empty list",
            "at least one value",
        )),
        Some(list) => list
            .iter()
            .map(|s| {
                parse(s.trim()).map_err(|e| match e {
                    Error::Argument {
                        value, expected, ..
                    } => Error::argument(format!("sweep {key}"), value, expected),
                    other => other,
                })
            })
            .collect(),
    }
}

/// The values of a number list key (`[None]`: the world's, when absent).
fn numbers(key: &str, v: Option<&[f64]>) -> Result<Vec<Option<f64>>> {
    match v {
        None => Ok(vec![None]),
        Some([]) => Err(Error::argument(
            format!("sweep {key}"),
            "an empty list",
            "at least one value",
        )),
        Some(list) => Ok(list.iter().map(|&x| Some(x)).collect()),
    }
}

impl SweepFile {
    /// Reads a spec file; `label` names it in errors.
    ///
    /// # Errors
    /// [`Error::Syntax`] for malformed TOML or an unknown key (the message
    /// names it, with its line).
    pub fn parse(text: &str, label: &str) -> Result<SweepFile> {
        toml::from_str(text).map_err(|e| Error::Syntax {
            file: label.to_string(),
            message: e.to_string().trim_end().to_string(),
        })
    }

    /// This file with `other`'s keys where `other` has them.
    #[must_use]
    pub fn overridden_by(&self, other: &SweepFile) -> SweepFile {
        let mut out = self.clone();
        for k in &KEYS {
            if let Some(w) = (k.get)(other) {
                (k.put)(&mut out, w);
            }
        }
        out
    }

    /// Whether any key is given.
    pub fn any(&self) -> bool {
        KEYS.iter().any(|k| (k.get)(self).is_some())
    }

    /// The sweep these keys describe on `world`.
    ///
    /// # Errors
    /// [`Error::Argument`] naming the key and the bad value, or an empty
    /// list.
    pub fn resolve(&self, world: &World) -> Result<SweepSpec> {
        let mut spec = SweepSpec::empty();
        for k in &KEYS {
            (k.resolve)(self, world, &mut spec)?;
        }
        spec.validate(world)?;
        Ok(spec)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_has_each_axis_and_field_once_in_order() {
        assert_eq!(axes().count(), AXIS_COUNT);
        let mut keys: Vec<&str> = KEYS.iter().map(|k| k.key).collect();
        // The spec file's fields are the keys, in order.
        let all = SweepFile {
            cases: Some(vec!["a".into()]),
            resolutions: Some(vec![1.0]),
            inflations: Some(vec![0.1]),
            inflation_shape: Some("disk".into()),
            planners: Some(vec!["offline".into()]),
            heuristics: Some(vec!["zero".into()]),
            modes: Some(vec!["plan-then-drive".into()]),
            controllers: Some(vec!["pi".into()]),
            kp_v: Some(vec![1.0]),
            ki_v: Some(vec![0.0]),
            kp_omega: Some(vec![2.0]),
            ki_omega: Some(vec![0.0]),
            noise: Some(vec!["none".into()]),
            physics_noise: Some(vec!["none".into()]),
            seeds: Some(Seeds::List(vec![1])),
            model: Some("both".into()),
            cost_model: Some("course".into()),
            world: Some("lab.toml".into()),
        };
        let text = toml::to_string(&all).unwrap();
        let written: Vec<&str> = text
            .lines()
            .filter_map(|l| l.split_once(" = ").map(|(k, _)| k))
            .collect();
        assert_eq!(written, keys);
        // Each key's get and put read and write its own field.
        for k in &KEYS {
            let mut one = SweepFile::default();
            (k.put)(&mut one, (k.get)(&all).unwrap());
            assert_eq!((k.get)(&one), (k.get)(&all), "{}", k.key);
            assert_eq!(
                KEYS.iter().filter(|o| (o.get)(&one).is_some()).count(),
                1,
                "{}",
                k.key
            );
        }
        keys.sort_unstable();
        keys.dedup();
        assert_eq!(keys.len(), KEYS.len());
        let mut ranks: Vec<u8> = KEYS.iter().filter_map(|k| Some(k.run?.rank)).collect();
        ranks.sort_unstable();
        ranks.dedup();
        assert_eq!(ranks.len(), KEYS.len());
    }
}
