//! `fourbar-landing-gear cross-check [--out DIR] [FMU]` ([`run`]): writes the FMU's FMI Cross-Check
//! packages (the layout of modelica/fmi-cross-check, rules 4.1, section 9.1):
//!
//! ```text
//! DIR/fmus/{2.0,3.0}/{cs,me}/<platform>/<tool>/<version>/<model>/
//!     <model>.fmu  <model>_in.csv  <model>_ref.csv  <model>_ref.opt  ReadMe.md
//! ```
//!
//! An FMI 3.0 FMU (`target/fmu/fmi3/`) goes under `fmus/3.0` with its FMI 3.0 platform folders
//! (`x86_64-linux`, ...); its variables are read from the declaration it was rendered from
//! (`modelDescription/<model>.xml`, found by its modelName), after checking that the FMU's
//! instantiationToken is that declaration's.
//!
//! one folder per interface the FMU declares and per platform it holds a binary for. `<tool>`
//! and `<version>` are this package's name and version (Cargo.toml): the exporting tool.
//!
//! The reference comes from the model core (`landing_gear_model`), cold-solved at every time
//! point, never from the FMU: the cross-check then compares the packaged FMU against it. The
//! parameters, the inputs' start values and the experiment are read from the FMU's
//! modelDescription, and so is the list of outputs the reference must hold (fmpy's cross-check
//! reads every output from it).
use fmi_importer::platform::Platform3;
use landing_gear_md::{Fmi3Interface, ModelDescription, VarType, Variable};
use landing_gear_model::{ForceLaw, Gear, Members, Params, State};
use std::fmt::Write as _;
use std::io::Read;
use std::path::{Path, PathBuf};

/// The exporting tool as the cross-check layout names it: the root package,
/// whose `cross-check` command this is, and the workspace's version.
const TOOL: &str = "fourbar-landing-gear";
const TOOL_VERSION: &str = env!("CARGO_PKG_VERSION");
/// The repository (this crate is crates/cross-check).
const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");

/// FMI 2.0 platform folders and the extension of their shared library.
const PLATFORMS: [(&str, &str); 6] = [
    ("darwin64", "dylib"),
    ("linux32", "so"),
    ("linux64", "so"),
    ("win32", "dll"),
    ("win64", "dll"),
    ("c-code", ""),
];

/// The ramp's peak total load, as a multiple of the capacity (rounded up to 100 N of extra
/// load): far enough past the snap-through that a fifth of the run is overloaded.
const PEAK_OVER_CAPACITY: f64 = 1.2;

/// Tolerance written to `_ref.opt` for importers' solvers (the model has no states: a Model
/// Exchange importer only locates the two overload events with it).
const REL_TOL: f64 = 1e-6;

/// The command: `args` after `cross-check`; `default_fmu` is the packaged
/// `target/fmu/FourBarLandingGear.fmu`.
pub fn run(args: &[String], default_fmu: &Path) -> Result<(), String> {
    let mut out: Option<PathBuf> = None;
    let mut fmu: Option<PathBuf> = None;
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        match arg.as_str() {
            "--out" => out = Some(it.next().ok_or("--out needs a folder")?.into()),
            flag if flag.starts_with('-') => {
                return Err(format!(
                "unknown option {flag}; usage: fourbar-landing-gear cross-check [--out DIR] [FMU]"
            ))
            }
            path if fmu.is_none() => fmu = Some(path.into()),
            extra => return Err(format!("unexpected argument {extra}: only one FMU")),
        }
    }
    let fmu = fmu.unwrap_or_else(|| default_fmu.to_path_buf());
    // Default: target/cross-check beside target/fmu/, wherever the command is run from.
    let out = out.unwrap_or_else(|| {
        default_fmu
            .ancestors()
            .nth(2)
            .unwrap_or(Path::new("target"))
            .join("cross-check")
    });
    let package = Package::read(&fmu)?;
    let files = package.files()?;
    for dir in package.folders(&out)? {
        std::fs::create_dir_all(&dir)
            .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
        let model = &package.md.model_name;
        std::fs::copy(&fmu, dir.join(format!("{model}.fmu")))
            .map_err(|e| format!("cannot copy {} into {}: {e}", fmu.display(), dir.display()))?;
        for (name, text) in &files {
            let path = dir.join(name);
            std::fs::write(&path, text)
                .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        }
        // Only the ReadMe differs between folders: it names the interface and platform.
        let (interface, platform) = interface_and_platform(&dir);
        std::fs::write(dir.join("ReadMe.md"), package.readme(interface, platform))
            .map_err(|e| format!("cannot write the ReadMe.md in {}: {e}", dir.display()))?;
        println!("{}", dir.display());
    }
    println!("{}", package.summary());
    Ok(())
}

/// The FMU and what the packages are made of.
struct Package {
    md: ModelDescription,
    platforms: Vec<&'static str>,
    gear: Gear,
    g: f64,
    mass: f64,
    experiment: Experiment,
    peak_load: f64,
}

struct Experiment {
    start: f64,
    stop: f64,
    step: f64,
}

impl Experiment {
    fn times(&self) -> Vec<f64> {
        let n = ((self.stop - self.start) / self.step).round() as usize;
        // start + k h, as masters compute their communication points (not a running sum).
        (0..=n).map(|k| self.start + k as f64 * self.step).collect()
    }
}

impl Package {
    fn read(fmu: &Path) -> Result<Package, String> {
        let file =
            std::fs::File::open(fmu).map_err(|e| format!("cannot open {}: {e}", fmu.display()))?;
        let mut archive = zip::ZipArchive::new(file)
            .map_err(|e| format!("{} is not a zip archive: {e}", fmu.display()))?;
        let mut xml = String::new();
        archive
            .by_name("modelDescription.xml")
            .map_err(|e| format!("{} has no modelDescription.xml: {e}", fmu.display()))?
            .read_to_string(&mut xml)
            .map_err(|e| {
                format!(
                    "cannot read the modelDescription.xml of {}: {e}",
                    fmu.display()
                )
            })?;
        let fmi3 = xml.contains("fmiVersion=\"3.0\"");
        let md = if fmi3 {
            fmi3_declaration(&xml)?
        } else {
            ModelDescription::parse(&xml).map_err(|e| format!("modelDescription.xml: {e}"))?
        };
        let names: Vec<&str> = archive.file_names().collect();
        let candidates: Vec<(&'static str, &'static str)> = if fmi3 {
            Platform3::ALL
                .iter()
                .map(|p| (p.folder(), p.extension()))
                .collect()
        } else {
            PLATFORMS.to_vec()
        };
        let platforms: Vec<&'static str> = candidates
            .iter()
            .filter(|(platform, ext)| {
                let binary = format!("binaries/{platform}/{}.{ext}", md.model_identifier);
                !ext.is_empty() && names.contains(&binary.as_str())
            })
            .map(|(platform, _)| *platform)
            .collect();
        if platforms.is_empty() {
            return Err(format!(
                "{} holds no binaries/<platform>/{}.(so|dll|dylib)",
                fmu.display(),
                md.model_identifier
            ));
        }

        let start = |name: &str| -> Result<f64, String> {
            let v = md
                .variable(name)
                .ok_or_else(|| format!("the FMU has no variable {name}"))?;
            v.start
                .as_deref()
                .ok_or_else(|| format!("{name} has no start value"))?
                .parse()
                .map_err(|_| format!("{name}: start value {:?} is not a number", v.start))
        };
        let code = start("forceLaw")?;
        let params = Params {
            a: start("a")?,
            b: start("b")?,
            l0: start("L0")?,
            k_s: start("k_s")?,
            law: ForceLaw::from_code(code as i32)
                .ok_or(format!("forceLaw = {code} is not 1 or 2"))?,
        };
        let gear = Gear::new(params).map_err(|e| format!("the FMU's start values: {e}"))?;
        let (g, mass) = (start("g")?, start("mass")?);

        let inputs: Vec<&str> = md
            .variables
            .iter()
            .filter(|v| v.causality == "input")
            .map(|v| v.name.as_str())
            .collect();
        if inputs != ["mass", "load"] {
            return Err(format!(
                "the FMU's inputs are {inputs:?}; this command writes signals for mass and load"
            ));
        }

        let experiment_value = |key: &str, default: f64| -> Result<f64, String> {
            md.default_experiment.get(key).map_or(Ok(default), |v| {
                v.parse()
                    .map_err(|_| format!("DefaultExperiment {key} = {v:?} is not a number"))
            })
        };
        let experiment = Experiment {
            start: experiment_value("startTime", 0.0)?,
            stop: experiment_value("stopTime", 1.0)?,
            step: experiment_value("stepSize", 0.01)?,
        };
        if !(experiment.stop > experiment.start && experiment.step > 0.0) {
            return Err("the DefaultExperiment needs startTime < stopTime and stepSize > 0".into());
        }
        // The ramp peaks at a communication point and the last one is the stop time.
        let steps = (experiment.stop - experiment.start) / experiment.step;
        if (steps - steps.round()).abs() > 1e-9 * steps || steps.round() as u64 % 2 != 0 {
            return Err(format!(
                "the DefaultExperiment's stepSize must divide the run into an even number of steps (it makes {steps})"
            ));
        }

        let weight = mass * g;
        let capacity = gear.capacity();
        if weight >= capacity {
            return Err(format!(
                "the start mass already overloads the gear ({weight} N >= capacity {capacity} N)"
            ));
        }
        let peak_load = ((PEAK_OVER_CAPACITY * capacity - weight) / 100.0).ceil() * 100.0;
        Ok(Package {
            md,
            platforms,
            gear,
            g,
            mass,
            experiment,
            peak_load,
        })
    }

    /// The interfaces the FMU declares, as the layout names them.
    fn interfaces(&self) -> Vec<&'static str> {
        let mut interfaces = Vec::new();
        if !self.md.co_simulation.is_empty() {
            interfaces.push("cs");
        }
        if self.md.model_exchange.is_some() {
            interfaces.push("me");
        }
        interfaces
    }

    /// The package folders under `out`. Earlier packages of this model by this tool version are
    /// removed first, for every platform: the folders always describe the FMU just given.
    fn folders(&self, out: &Path) -> Result<Vec<PathBuf>, String> {
        let version_root = out.join("fmus").join(&self.md.fmi_version);
        for interface in ["cs", "me"] {
            let folders3 = Platform3::ALL.map(Platform3::folder);
            for platform in PLATFORMS.iter().map(|(p, _)| *p).chain(folders3) {
                let old = self.folder(&version_root, interface, platform);
                if old.exists() {
                    std::fs::remove_dir_all(&old).map_err(|e| {
                        format!("cannot remove the old package {}: {e}", old.display())
                    })?;
                }
            }
        }
        let mut folders = Vec::new();
        for interface in self.interfaces() {
            for platform in &self.platforms {
                folders.push(self.folder(&version_root, interface, platform));
            }
        }
        Ok(folders)
    }

    fn folder(&self, version_root: &Path, interface: &str, platform: &str) -> PathBuf {
        version_root
            .join(interface)
            .join(platform)
            .join(TOOL)
            .join(TOOL_VERSION)
            .join(&self.md.model_name)
    }

    /// Extra load at communication point k of n: up from 0 to the peak at mid-run, back to 0
    /// at the end (in whole multiples of peak/n, so the CSV shows round numbers).
    fn load_at(&self, k: usize, n: usize) -> f64 {
        let rise = n - (2 * k).abs_diff(n);
        self.peak_load * rise as f64 / n as f64
    }

    /// The files every folder shares: `_in.csv`, `_ref.csv`, `_ref.opt`.
    fn files(&self) -> Result<Vec<(String, String)>, String> {
        let model = &self.md.model_name;
        let outputs: Vec<&Variable> = self
            .md
            .outputs
            .iter()
            .map(|&i| &self.md.variables[i - 1])
            .collect();

        // Inputs at every communication point: exact for importers that interpolate linearly
        // (the rules) and for those that sample the file at their own communication points.
        let mut input = String::from("\"time\",\"mass\",\"load\"\n");
        let mut reference = quoted_header(outputs.iter().map(|v| v.name.as_str()));
        let times = self.experiment.times();
        let n = times.len() - 1;
        for (k, &t) in times.iter().enumerate() {
            let load = self.load_at(k, n);
            writeln!(
                input,
                "{},{},{}",
                number(t),
                number(self.mass),
                number(load)
            )
            .unwrap();
            // The total load as the FMU forms it.
            let w = self.mass * self.g + load;
            let sol = self
                .gear
                .solve(w, None)
                .map_err(|e| format!("W = {w} N: {e}"))?;
            let mut row = vec![number(t)];
            for v in &outputs {
                row.push(self.output(v, w, &sol.state)?);
            }
            writeln!(reference, "{}", row.join(",")).unwrap();
        }

        let e = &self.experiment;
        let options = format!(
            "StartTime, {}\nStopTime, {}\nStepSize, {}\nRelTol, {}\n",
            number(e.start),
            number(e.stop),
            number(e.step),
            number(REL_TOL)
        );
        Ok(vec![
            (format!("{model}_in.csv"), input),
            (format!("{model}_ref.csv"), reference),
            (format!("{model}_ref.opt"), options),
        ])
    }

    /// Output `v` under the total load `w` (N) with the model core's equilibrium `s`, as a
    /// CSV cell.
    fn output(&self, v: &Variable, w: f64, s: &State) -> Result<String, String> {
        // The limits count as overloaded (docs/model.md, "Outside the stable range"); past
        // them the state is the limiting configuration, which solve() returns.
        let overloaded = w >= self.gear.capacity() || w <= self.gear.full_extension_load();
        // The FMU's own output map, on the outputs of the model core's equilibrium.
        let o = gear_load::model::Outputs::from_state(s, w, self.gear.capacity(), overloaded);
        let var = gear_load::vars::VARIABLES.iter().find(|i| i.name == v.name);
        let value = match var.map(|i| i.var) {
            // Booleans are 0 and 1 in cross-check CSVs.
            Some(gear_load::vars::Var::Overloaded) => f64::from(u8::from(overloaded)),
            Some(var) if gear_load::model::outputs::get(&o, var).is_some() => {
                gear_load::model::outputs::get(&o, var).unwrap_or(f64::NAN)
            }
            // The member loads: the free body of the configuration under its spring force.
            Some(var) if gear_load::model::member_index(var).is_some() => {
                let p = self.gear.params();
                let loads = Members::new(p.a, p.b).at(s.alpha, s.spring_force);
                gear_load::model::member_index(var).map_or(f64::NAN, |i| loads.to_array()[i])
            }
            _ => {
                let why = "that the cross-check cannot compute from the model core";
                return Err(format!("the FMU has an output {} {why}", v.name));
            }
        };
        if (v.var_type == VarType::Boolean) != (v.name == "overloaded") {
            return Err(format!(
                "output {} is of type {}",
                v.name,
                v.var_type.name()
            ));
        }
        Ok(number(value))
    }

    /// When the ramp is overloaded, for the ReadMe and the summary.
    fn overload_window(&self) -> Option<(f64, f64)> {
        let capacity = self.gear.capacity();
        let times = self.experiment.times();
        let n = times.len() - 1;
        let over: Vec<f64> = (0..=n)
            .filter(|&k| self.mass * self.g + self.load_at(k, n) >= capacity)
            .map(|k| times[k])
            .collect();
        Some((*over.first()?, *over.last()?))
    }

    fn summary(&self) -> String {
        let weight = self.mass * self.g;
        let (from, to) = self.overload_window().unwrap_or((f64::NAN, f64::NAN));
        format!(
            "{} ({TOOL} {TOOL_VERSION}), platforms {}: load 0 -> {} -> 0 N on {} kg (W = {:.1} -> {:.1} N), \
             capacity {:.1} N, overloaded from t = {from} to {to} s",
            self.md.model_name,
            self.platforms.join(", "),
            number(self.peak_load),
            number(self.mass),
            weight,
            weight + self.peak_load,
            self.gear.capacity(),
        )
    }

    fn readme(&self, interface: &str, platform: &str) -> String {
        let model = &self.md.model_name;
        let e = &self.experiment;
        let weight = self.mass * self.g;
        let capacity = self.gear.capacity();
        let (from, to) = self.overload_window().unwrap_or((f64::NAN, f64::NAN));
        let interface_name = if interface == "cs" {
            "Co-Simulation"
        } else {
            "Model Exchange"
        };
        let v = if self.md.fmi_version == "3.0" {
            "fmi3"
        } else {
            "fmi2"
        };
        let overload_status = if self.md.variable("warnOnOverload").is_some() {
            format!("{v}OK and logs one message when an overload starts and one when it ends (with the \
             Boolean parameter `warnOnOverload` = true: {v}Warning)")
        } else {
            format!("{v}Warning with a message naming the load and the capacity")
        };
        let interpolation = if v == "fmi3" {
            "FMI 3.0 has no input derivatives, so a Co-Simulation master always sees them one step late."
        } else {
            "The FMU can interpolate inputs \
             (`canInterpolateInputs`, first derivatives) and with the input's slope set by \
             `fmi2SetRealInputDerivatives` it returns the reference at every communication point."
        };
        // Where the ramp crosses the capacity, up and down.
        let crossing = (capacity - weight) / self.peak_load * (e.stop - e.start) / 2.0;
        let (up, down) = (e.start + crossing, e.stop - crossing);
        let outputs: Vec<String> = self
            .md
            .outputs
            .iter()
            .map(|&i| format!("`{}`", self.md.variables[i - 1].name))
            .collect();
        format!(
            "# {model}: FMI {fmi} {interface_name}, {platform}\n\
             \n\
             Exported by {TOOL} {TOOL_VERSION} (the Rust project that builds this FMU). The model is the \
             static load-deflection behaviour of a four-bar linkage UAV landing gear with a coil spring \
             (Son, Adipta & Bur, Int. J. Technology 10(8), 2019): given the supported `mass` (kg) and an \
             extra vertical `load` (N), it returns the equilibrium of the linkage. It has no continuous \
             states; its outputs are algebraic in its inputs. The FMU holds the binaries for {platforms} \
             and documents itself in `documentation/index.html`.\n\
             \n\
             ## The test\n\
             \n\
             - `{model}_in.csv`: `mass` = {mass} kg throughout, `load` ramps linearly from 0 to {peak} N \
             at t = {mid} s and back to 0 at t = {stop} s, one row per communication point (interpolate \
             linearly between rows). The total load W = mass g + load = {w0:.1} -> {wpeak:.1} N crosses the \
             capacity (the snap-through peak load, {capacity:.1} N) on the way up and on the way down.\n\
             - `{model}_ref.csv`: every output ({outputs}) at every communication point, with all \
             parameters at their start values. The load reaches the capacity at t = {up:.4} s and falls \
             below it at t = {down:.4} s: in the rows from t = {from} s to t = {to} s no equilibrium exists, the outputs hold the snap-through configuration, \
             `verticalLoad` still reports the applied W and `overloaded` is 1; the FMU returns \
             {overload_status}.\n\
             - `{model}_ref.opt`: start {start} s, stop {stop} s, step {step} s, relative tolerance {tol}.\n\
             \n\
             The reference is the model's exact answer at each time point: the equilibrium under that \
             time's input, computed by the project's model core directly (not through the FMU). A \
             Co-Simulation master that holds the input over each step (fmpy's `simulate_fmu` does, by \
             default) sees the outputs one step late. {interpolation} In \
             Model Exchange the outputs follow the input at once, and the overload starts and ends \
             with a state event (two event indicators).\n\
             \n\
             ## Reproducing\n\
             \n\
             In the project: `cargo build --release`, then `scripts/cross-check [FMU]` writes these \
             folders into `target/cross-check/`. Its test suite checks them with \
             `fmpy.cross_check.validate_vendor_repo.validate_test_fmu` and simulates each FMU in fmpy \
             with `_in.csv` and `_ref.opt`, comparing the result with `_ref.csv` \
             (`fmpy.cross_check.validate_result`, and to 1e-9 relative at the time points).\n",
            fmi = self.md.fmi_version,
            platforms = self.platforms.join(", "),
            mass = number(self.mass),
            peak = number(self.peak_load),
            mid = number(e.start + (e.stop - e.start) / 2.0),
            stop = number(e.stop),
            start = number(e.start),
            step = number(e.step),
            tol = number(REL_TOL),
            w0 = weight,
            wpeak = weight + self.peak_load,
            outputs = outputs.join(", "),
        )
    }
}

/// The FMI 2.0-shaped declaration an FMI 3.0 modelDescription was rendered from, with
/// `fmi_version` "3.0": the repository's source of the same modelName and instantiationToken.
fn fmi3_declaration(xml: &str) -> Result<ModelDescription, String> {
    let root = Path::new(ROOT);
    for fmu in packaging::FMUS {
        let source = std::fs::read_to_string(root.join(fmu.model_description))
            .map_err(|e| format!("cannot read {}: {e}", fmu.model_description))?;
        let interface =
            Fmi3Interface::parse(&source).map_err(|e| format!("{}: {e}", fmu.model_description))?;
        let mut md = interface.md;
        if !xml.contains(&format!("modelName=\"{}\"", md.model_name)) {
            continue;
        }
        let token = format!("instantiationToken=\"{}\"", interface.instantiation_token);
        if !xml.contains(&token) {
            return Err(format!(
                "the FMU's instantiationToken is not the one of {} ({token}): it was built from another declaration",
                fmu.model_description
            ));
        }
        md.fmi_version = "3.0".into();
        return Ok(md);
    }
    Err("the FMI 3.0 FMU's modelName is none of this project's FMUs".into())
}

/// `(interface, platform)` of a package folder `.../<interface>/<platform>/<tool>/<version>/<model>`.
fn interface_and_platform(dir: &Path) -> (&str, &str) {
    let part = |n: usize| {
        dir.ancestors()
            .nth(n)
            .and_then(Path::file_name)
            .and_then(|s| s.to_str())
            .unwrap_or("")
    };
    (part(4), part(3))
}

/// The CSV header: time, then the names, each in double quotes.
fn quoted_header<'a>(names: impl Iterator<Item = &'a str>) -> String {
    let mut header = String::from("\"time\"");
    for name in names {
        write!(header, ",\"{name}\"").unwrap();
    }
    header.push('\n');
    header
}

/// A number as a C floating-point literal that reads back to the same f64: plain decimals for
/// everyday magnitudes, exponent notation for very small or large ones.
fn number(v: f64) -> String {
    if v == 0.0 || (1e-4..1e7).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

#[cfg(test)]
mod tests {
    use super::number;

    #[test]
    fn numbers_read_back_exactly() {
        for v in [
            0.0,
            -0.0,
            0.01,
            1.0 / 3.0,
            3580.9,
            1.5e-12,
            -2.5e9,
            6.973e-3,
            1e-4,
            1e7,
        ] {
            let text = number(v);
            assert_eq!(
                text.parse::<f64>().unwrap().to_bits(),
                v.to_bits(),
                "{v} -> {text}"
            );
            assert!(!text.contains(['+', ' ']), "{text}");
        }
        assert_eq!(number(0.01), "0.01");
        assert_eq!(number(1.5e-12), "1.5e-12");
    }
}
