//! The figures as tables, one section per FMU, and the page: the tables, the machine and the
//! prose of `performance.md.in`.

use crate::callgrind::{Callgrind, CALLS};
use crate::cases::{
    Check, Sequence, StepBench, CALLGRIND_STEPS, COUNTER_CHECK_STEPS, INSTANTIATIONS, PERIOD,
    ROUNDS, STEPS, SWEEP_STROKE,
};
use crate::driver::Timing;
use crate::replay::{LoadReplay, StrokeReplay};
use crate::template;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::process::Command;

const TEMPLATE_NAME: &str = "benches/fmu/performance.md.in";
const TEMPLATE: &str = include_str!("performance.md.in");

/// Everything measured on one FMU.
pub struct Measured {
    pub bench: &'static StepBench,
    pub fmu_bytes: u64,
    pub so_bytes: u64,
    /// Instantiate + initialization, median and minimum, us.
    pub initialization_us: (f64, f64),
    /// One per `bench.sequences`.
    pub sequences: Vec<SequenceFigures>,
    pub counter_check: Option<CounterCheck>,
    /// criterion id, what it measures, median ns if it ran.
    pub criterion: Vec<(&'static str, &'static str, Option<f64>)>,
}

pub struct SequenceFigures {
    pub sequence: Sequence,
    pub timing: Timing,
    pub callgrind: Option<Callgrind>,
    pub check: CheckFigures,
}

pub enum CheckFigures {
    Load(LoadReplay),
    Stroke(StrokeReplay),
}

/// The allocating sequence, through both allocation counters.
pub struct CounterCheck {
    pub sequence: Sequence,
    pub replay: LoadReplay,
    pub callgrind: Option<Callgrind>,
}

/// One FMU's section: its figures, or none when its file is missing.
pub struct Section {
    pub bench: &'static StepBench,
    pub measured: Option<Measured>,
}

fn yes(ok: bool) -> &'static str {
    if ok {
        "**met**"
    } else {
        "**missed**"
    }
}

fn f1(x: f64) -> String {
    format!("{x:.1}")
}

fn allocations(c: &Option<Callgrind>) -> String {
    c.as_ref()
        .map_or("n/a".into(), |c| match c.allocations_per_step {
            0.0 => "0".to_string(),
            x if x >= 0.1 => format!("{x:.2}"),
            // A few allocations over thousands of steps must not round to a zero.
            x => format!("{x:.4} ({} in {} steps)", c.allocations, grouped(c.steps)),
        })
}

/// One markdown table row; an empty cell as `| |`.
fn table_row(cells: impl IntoIterator<Item = String>) -> String {
    let mut row = String::from("|");
    for c in cells {
        if c.is_empty() {
            row.push_str(" |");
        } else {
            let _ = write!(row, " {c} |");
        }
    }
    row.push('\n');
    row
}

fn deviation(d: f64) -> String {
    if d == 0.0 {
        "0 (same bits)".to_string()
    } else {
        format!("{d:.1e}")
    }
}

/// 100000 as "100 000".
fn grouped(n: usize) -> String {
    let digits = n.to_string();
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i) % 3 == 0 {
            out.push(' ');
        }
        out.push(c);
    }
    out
}

/// A markdown table with one column per sequence, then target and verdict.
struct StepTable<'a> {
    figures: &'a [SequenceFigures],
    text: String,
}

impl<'a> StepTable<'a> {
    fn new(figures: &'a [SequenceFigures]) -> StepTable<'a> {
        let mut text = String::from("| per step |");
        for f in figures {
            let _ = write!(text, " {} |", f.sequence.title());
        }
        text.push_str(" target | |\n|---|");
        text.push_str(&"---:|".repeat(figures.len()));
        text.push_str("---|---|\n");
        StepTable { figures, text }
    }

    fn row(
        &mut self,
        label: &str,
        cell: impl Fn(&SequenceFigures) -> String,
        target: &str,
        verdict: &str,
    ) {
        let mut cells = vec![label.to_string()];
        cells.extend(self.figures.iter().map(cell));
        cells.extend([target.to_string(), verdict.to_string()]);
        self.text.push_str(&table_row(cells));
    }
}

fn figures_of(figures: &[SequenceFigures], sequence: Sequence) -> &SequenceFigures {
    figures
        .iter()
        .find(|f| f.sequence == sequence)
        .expect("a target's sequence is one of the FMU's sequences")
}

fn load_replay(f: &SequenceFigures) -> &LoadReplay {
    match &f.check {
        CheckFigures::Load(r) => r,
        CheckFigures::Stroke(_) => unreachable!("a load-driven check on a stroke replay"),
    }
}

fn stroke_replay(f: &SequenceFigures) -> &StrokeReplay {
    match &f.check {
        CheckFigures::Stroke(r) => r,
        CheckFigures::Load(_) => unreachable!("a stroke check on a load replay"),
    }
}

/// The per-step table of one FMU.
fn step_table(m: &Measured) -> String {
    let b = m.bench;
    let mut t = StepTable::new(&m.sequences);
    t.row(
        &format!("wall time, median of {ROUNDS} rounds (min), ns"),
        |f| format!("{} ({})", f1(f.timing.median_ns), f1(f.timing.min_ns)),
        "-",
        "",
    );
    let (target_sequence, target) = b.targets.instructions;
    let verdict = figures_of(&m.sequences, target_sequence)
        .callgrind
        .as_ref()
        .map_or("not measured", |c| yes(c.instructions_per_step <= target));
    t.row(
        "instructions, callgrind, SetReal + DoStep + GetReal inclusive",
        |f| {
            f.callgrind
                .as_ref()
                .map_or("n/a".into(), |c| f1(c.instructions_per_step))
        },
        &format!("<= {target} ({})", target_sequence.name()),
        verdict,
    );
    for call in CALLS {
        t.row(
            &format!("&nbsp;&nbsp;of which `{call}`"),
            |f| {
                f.callgrind
                    .as_ref()
                    .and_then(|c| c.per_call.iter().find(|(n, _)| n == call))
                    .map_or("n/a".into(), |(_, x)| f1(*x))
            },
            "",
            "",
        );
    }
    let (allocations_target, allocations_verdict) = if b.targets.no_allocations {
        let verdict = m
            .sequences
            .iter()
            .map(|f| f.callgrind.as_ref().map(|c| c.allocations_per_step == 0.0))
            .collect::<Option<Vec<bool>>>()
            .map_or("not measured", |zero| yes(zero.iter().all(|&z| z)));
        ("0", verdict)
    } else {
        ("", "")
    };
    let packaged_allocations = |t: &mut StepTable| {
        t.row(
            "heap allocations, packaged FMU (callgrind: calls to malloc & co.)",
            |f| allocations(&f.callgrind),
            allocations_target,
            allocations_verdict,
        )
    };
    let max_deviation = m
        .sequences
        .iter()
        .map(|f| match &f.check {
            CheckFigures::Load(r) => r.deviation,
            CheckFigures::Stroke(r) => r.deviation,
        })
        .fold(0.0, f64::max);
    let deviation_target = format!("<= {:e}", b.targets.deviation);
    let deviation_ok = yes(max_deviation <= b.targets.deviation);

    match b.check {
        Check::LoadInProcess {
            mean_evaluations: (mean_sequence, mean_target),
            max_evaluations: (max_sequence, max_target),
        } => {
            let mean = load_replay(figures_of(&m.sequences, mean_sequence)).mean_evaluations;
            t.row(
                "load-law evaluations, mean",
                |f| format!("{:.4}", load_replay(f).mean_evaluations),
                &format!("<= {mean_target} ({})", mean_sequence.name()),
                yes(mean <= mean_target),
            );
            let max = load_replay(figures_of(&m.sequences, max_sequence)).max_evaluations;
            t.row(
                "load-law evaluations, max",
                |f| load_replay(f).max_evaluations.to_string(),
                &format!("<= {max_target} ({})", max_sequence.name()),
                yes(max <= max_target),
            );
            t.row(
                "steps by evaluations (evaluations: steps)",
                |f| {
                    load_replay(f)
                        .histogram
                        .iter()
                        .enumerate()
                        .filter(|(_, &c)| c > 0)
                        .map(|(k, c)| format!("{}: {c}", k + 1))
                        .collect::<Vec<_>>()
                        .join(", ")
                },
                "",
                "",
            );
            let none = m.sequences.iter().all(|f| load_replay(f).allocations == 0);
            t.row(
                "heap allocations, in-process (counting allocator)",
                |f| (load_replay(f).allocations as f64 / STEPS as f64).to_string(),
                "0",
                yes(none),
            );
            packaged_allocations(&mut t);
            t.row(
                "largest deviation from a cold solve, relative",
                |f| deviation(load_replay(f).deviation),
                &deviation_target,
                deviation_ok,
            );
            t.row(
                &format!("checksum of the outputs ({STEPS} steps; FMU = rlib = model core)"),
                |f| format!("`{:016x}`", f.timing.checksum.0),
                "identical",
                "**met**",
            );
        }
        Check::StrokeCore => {
            t.row(
                "steps by regime (model core): off the ground, on the linkage, past the peak, beyond the travel",
                |f| {
                    let r = stroke_replay(f);
                    let [free, linkage, past_peak, bottomed] = r.regimes;
                    format!(
                        "{free}, {linkage}, {past_peak}, {bottomed} (travel {:.4} m)",
                        r.travel
                    )
                },
                "",
                "",
            );
            packaged_allocations(&mut t);
            t.row(
                "largest deviation from the model core (`StrokeGear::evaluate`), relative",
                |f| deviation(stroke_replay(f).deviation),
                &deviation_target,
                deviation_ok,
            );
            t.row(
                &format!("checksum of the outputs ({STEPS} steps)"),
                |f| {
                    let core = stroke_replay(f).checksum;
                    if core == f.timing.checksum {
                        format!("`{:016x}` (= model core)", core.0)
                    } else {
                        format!(
                            "`{:016x}` (model core `{:016x}`)",
                            f.timing.checksum.0, core.0
                        )
                    }
                },
                "",
                "",
            );
        }
    }
    t.text
}

/// The once-per-instance table of one FMU.
fn once_table(m: &Measured) -> String {
    let b = m.bench;
    let mut t = String::from("| once | value | target | |\n|---|---:|---|---|\n");
    let (init_us, init_min_us) = m.initialization_us;
    let (target, verdict) = b
        .targets
        .initialization_us
        .map_or((String::new(), ""), |max| {
            (format!("< {max}"), yes(init_us < max))
        });
    t.push_str(&table_row([
        format!("instantiate + initialization, median of {INSTANTIATIONS} (min), us"),
        format!("{init_us:.2} ({init_min_us:.2})"),
        target,
        verdict.into(),
    ]));
    let (target, verdict) = b.targets.fmu_bytes.map_or((String::new(), ""), |max| {
        (
            format!("< {} KB", max as f64 / 1000.0),
            yes(m.fmu_bytes < max),
        )
    });
    t.push_str(&table_row([
        format!("{}, bytes", b.file),
        format!("{} ({:.1} KB)", m.fmu_bytes, m.fmu_bytes as f64 / 1000.0),
        target,
        verdict.into(),
    ]));
    t.push_str(&table_row([
        "its shared object, uncompressed, bytes".into(),
        m.so_bytes.to_string(),
        String::new(),
        String::new(),
    ]));
    for (id, what, median) in &m.criterion {
        t.push_str(&table_row([
            format!("criterion `{id}`: {what}, median ns"),
            median.map_or("not run".into(), f1),
            String::new(),
            String::new(),
        ]));
    }
    t
}

fn counter_check_text(c: &CounterCheck) -> String {
    format!(
        "Counter checks ({} case, {}): in-process {:.2} allocations per step, {} in the worst \
         step; callgrind {} per step. Zero above is therefore a measured zero.\n",
        c.sequence.name(),
        c.sequence.description(),
        c.replay.allocations as f64 / COUNTER_CHECK_STEPS as f64,
        c.replay.max_allocations_in_a_step,
        allocations(&c.callgrind)
    )
}

/// One FMU's tables, as printed and as written into the page.
pub fn section(s: &Section) -> String {
    match &s.measured {
        None => format!(
            "Not measured: `target/fmu/{}` was not there when this was written \
             (`cargo build --release` packages it).\n",
            s.bench.file
        ),
        Some(m) => {
            let mut text = format!("{}\n{}", step_table(m), once_table(m));
            if let Some(c) = &m.counter_check {
                text.push('\n');
                text.push_str(&counter_check_text(c));
            }
            text
        }
    }
}

/// `nproc`, CPU model and rustc version, as a markdown list.
pub fn machine() -> String {
    let cpus = std::thread::available_parallelism()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "?".into());
    let model = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split_once(':'))
                .map(|(_, m)| m.trim().to_string())
        })
        .unwrap_or_else(|| "unknown".into());
    let rustc = Command::new("rustc")
        .arg("-V")
        .output()
        .ok()
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_else(|| "unknown".into());
    format!("- `nproc`: {cpus}\n- CPU: {model}\n- {rustc}\n")
}

/// The page: the template filled with the sections (in the order of `cases::BENCHES`), the
/// machine and the benchmark's constants.
pub fn page(sections: &[Section], machine: &str) -> Result<String, String> {
    let mut values = BTreeMap::new();
    let mut set = |name: String, value: String| {
        if values.insert(name.clone(), value).is_some() {
            return Err(format!("{TEMPLATE_NAME}: two values for {{{name}}}"));
        }
        Ok(())
    };
    for s in sections {
        let b = s.bench;
        set(format!("{}_step", b.key), b.step_text())?;
        set(
            format!("{}_results", b.key),
            section(s).trim_end().to_string(),
        )?;
    }
    set("machine".into(), machine.trim_end().to_string())?;
    set("rounds".into(), ROUNDS.to_string())?;
    set("steps_grouped".into(), grouped(STEPS))?;
    set("period".into(), PERIOD.to_string())?;
    set("period_grouped".into(), grouped(PERIOD))?;
    set("sweep_stroke".into(), SWEEP_STROKE.to_string())?;
    set("sweep_half".into(), (SWEEP_STROKE / 2.0).to_string())?;
    let (n1, n2) = CALLGRIND_STEPS;
    set("callgrind_n1".into(), grouped(n1))?;
    set("callgrind_n2".into(), grouped(n2))?;
    set("callgrind_extra".into(), grouped(n2 - n1))?;
    set("instantiations".into(), INSTANTIATIONS.to_string())?;
    template::fill(TEMPLATE_NAME, TEMPLATE, &values)
}
