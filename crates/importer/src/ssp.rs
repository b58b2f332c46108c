//! SSP 1.0 system structures (`SystemStructure.ssd`), one model read and
//! written: components (FMUs under `resources/`) with their parameter
//! bindings, connections, a DefaultExperiment and OMSimulator's fixed-step
//! master (without its annotation OMSimulator cannot read the system; fmpy and
//! libcosim ignore it). The packaging writes the drop tests' SSP files with
//! [`SystemStructure::to_ssd`]; the campaign engine reads them with [`open`].
use crate::unpack::{extract, model_description};
use landing_gear_md::tree::Element;
use landing_gear_md::{ModelDescription, VarType};
use std::fmt::Write;
use std::fs;
use std::io::{Cursor, Read};
use std::path::{Path, PathBuf};

/// A value a parameter binding sets.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i64),
    Boolean(bool),
}

/// The campaign engine's name for a bound value.
pub type Bound = Value;

impl Value {
    pub fn as_f64(self) -> f64 {
        match self {
            Value::Real(x) => x,
            Value::Integer(i) => i as f64,
            Value::Boolean(b) => f64::from(u8::from(b)),
        }
    }
}

/// One FMU of the system.
#[derive(Clone, Debug, PartialEq)]
pub struct Component {
    pub name: String,
    /// Its FMU inside the SSP, e.g. resources/DropTestRig.fmu ([`resource`]).
    pub source: String,
    pub parameters: Vec<(String, Value)>,
}

/// `from` = (component, output), `to` = (component, input).
#[derive(Clone, Debug, PartialEq)]
pub struct Connection {
    pub from: (String, String),
    pub to: (String, String),
}

#[derive(Clone, Debug, PartialEq)]
pub struct SystemStructure {
    pub name: String,
    /// The description of the system (`<ssd:System>`).
    pub description: String,
    pub components: Vec<Component>,
    pub connections: Vec<Connection>,
    /// The DefaultExperiment, s.
    pub start_time: f64,
    pub stop_time: f64,
    /// The communication step of OMSimulator's fixed-step master, s.
    pub step_size: f64,
}

const OMS_NAMESPACE: &str =
    "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd";

/// The path of a component's FMU inside the SSP file.
pub fn resource(md: &ModelDescription) -> String {
    format!("resources/{}.fmu", md.model_identifier)
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// `x` as the shortest text that reads back to the same f64.
fn real(x: f64) -> String {
    format!("{x:?}")
}

fn kind(causality: &str) -> Option<&'static str> {
    Some(match causality {
        "input" => "input",
        "output" => "output",
        "parameter" => "parameter",
        "calculatedParameter" => "calculatedParameter",
        _ => return None,
    })
}

impl SystemStructure {
    /// The SSD text, with each component's connectors from its modelDescription
    /// (`models`, in the order of `components`), or what is wrong with it (a
    /// connection or binding that names no such variable, or the wrong kind of
    /// one). Enumerations get no connector: libcosim cannot read one.
    pub fn to_ssd(&self, models: &[&ModelDescription]) -> Result<String, String> {
        if models.len() != self.components.len() {
            return Err(format!(
                "{} components but {} modelDescriptions",
                self.components.len(),
                models.len()
            ));
        }
        let find = |component: &str| {
            self.components
                .iter()
                .position(|c| c.name == component)
                .map(|i| models[i])
                .ok_or_else(|| format!("no component {component}"))
        };
        for c in &self.connections {
            for ((component, variable), causality) in [(&c.from, "output"), (&c.to, "input")] {
                let v = find(component)?
                    .variable(variable)
                    .ok_or_else(|| format!("{component} has no variable {variable}"))?;
                if v.causality != causality {
                    return Err(format!(
                        "{component}.{variable} is {}, not an {causality}",
                        v.causality
                    ));
                }
            }
        }
        let mut s = String::new();
        let _ = writeln!(s, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
        let _ = writeln!(
            s,
            r#"<ssd:SystemStructureDescription xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" xmlns:oms="{OMS_NAMESPACE}" version="1.0" name="{}" generationTool="fourbar-landing-gear packaging">"#,
            escape(&self.name)
        );
        let _ = writeln!(
            s,
            r#"  <ssd:System name="root" description="{}">"#,
            escape(&self.description)
        );
        s.push_str("    <ssd:Elements>\n");
        for (c, md) in self.components.iter().zip(models) {
            write_component(&mut s, c, md)?;
        }
        s.push_str("    </ssd:Elements>\n");
        s.push_str("    <ssd:Connections>\n");
        for c in &self.connections {
            let _ = writeln!(
                s,
                r#"      <ssd:Connection startElement="{}" startConnector="{}" endElement="{}" endConnector="{}"/>"#,
                escape(&c.from.0),
                escape(&c.from.1),
                escape(&c.to.0),
                escape(&c.to.1)
            );
        }
        s.push_str("    </ssd:Connections>\n");
        let _ = writeln!(
            s,
            r#"    <ssd:Annotations><ssc:Annotation type="org.openmodelica"><oms:Annotations><oms:SimulationInformation><oms:FixedStepMaster description="oms-ma" stepSize="{}" relativeTolerance="1e-6"/></oms:SimulationInformation></oms:Annotations></ssc:Annotation></ssd:Annotations>"#,
            real(self.step_size)
        );
        s.push_str("  </ssd:System>\n");
        let _ = writeln!(
            s,
            r#"  <ssd:DefaultExperiment startTime="{}" stopTime="{}"><ssd:Annotations><ssc:Annotation type="org.openmodelica"><oms:Annotations><oms:SimulationInformation resultFile="{}_res.csv"/></oms:Annotations></ssc:Annotation></ssd:Annotations></ssd:DefaultExperiment>"#,
            real(self.start_time),
            real(self.stop_time),
            escape(&self.name)
        );
        s.push_str("</ssd:SystemStructureDescription>\n");
        Ok(s)
    }
}

fn write_component(s: &mut String, c: &Component, md: &ModelDescription) -> Result<(), String> {
    let _ = writeln!(
        s,
        r#"      <ssd:Component name="{}" type="application/x-fmu-sharedlibrary" source="{}">"#,
        escape(&c.name),
        escape(&c.source)
    );
    s.push_str("        <ssd:Connectors>\n");
    for v in &md.variables {
        let Some(kind) = kind(&v.causality) else {
            continue;
        };
        // libcosim 0.0.6's SSP parser aborts the process on an Enumeration
        // connector ("Don't know how to handle Enumeration type!"): an
        // enumeration (forceLaw) stays at its default, unconnected and unbound.
        if v.enumeration.is_some() {
            continue;
        }
        let ty = match v.var_type {
            VarType::Real => match &v.unit {
                Some(u) => format!(r#"<ssc:Real unit="{}"/>"#, escape(u)),
                None => "<ssc:Real/>".into(),
            },
            VarType::Integer => "<ssc:Integer/>".into(),
            VarType::Boolean => "<ssc:Boolean/>".into(),
            VarType::String => "<ssc:String/>".into(),
        };
        let _ = writeln!(
            s,
            r#"          <ssd:Connector name="{}" kind="{kind}">{ty}</ssd:Connector>"#,
            escape(&v.name)
        );
    }
    s.push_str("        </ssd:Connectors>\n");
    if !c.parameters.is_empty() {
        s.push_str("        <ssd:ParameterBindings>\n          <ssd:ParameterBinding>\n            <ssd:ParameterValues>\n");
        let _ = writeln!(
            s,
            r#"              <ssv:ParameterSet version="1.0" name="{}">"#,
            escape(&c.name)
        );
        s.push_str("                <ssv:Parameters>\n");
        for (name, value) in &c.parameters {
            let v = md
                .variable(name)
                .ok_or_else(|| format!("{} has no parameter {name}", c.name))?;
            if v.causality != "parameter" {
                return Err(format!(
                    "{}.{name} is {}, not a parameter",
                    c.name, v.causality
                ));
            }
            let value = match (*value, v.var_type) {
                (Value::Real(x), VarType::Real) => match &v.unit {
                    Some(u) => format!(r#"<ssv:Real value="{}" unit="{}"/>"#, real(x), escape(u)),
                    None => format!(r#"<ssv:Real value="{}"/>"#, real(x)),
                },
                (Value::Integer(i), VarType::Integer) => {
                    let element = if v.enumeration.is_some() {
                        "Enumeration"
                    } else {
                        "Integer"
                    };
                    format!(r#"<ssv:{element} value="{i}"/>"#)
                }
                (Value::Boolean(b), VarType::Boolean) => format!(r#"<ssv:Boolean value="{b}"/>"#),
                (value, ty) => {
                    return Err(format!(
                        "{}.{name} is a {}, not {value:?}",
                        c.name,
                        ty.name()
                    ))
                }
            };
            let _ = writeln!(
                s,
                r#"                  <ssv:Parameter name="{}">{value}</ssv:Parameter>"#,
                escape(name)
            );
        }
        s.push_str("                </ssv:Parameters>\n              </ssv:ParameterSet>\n            </ssd:ParameterValues>\n          </ssd:ParameterBinding>\n        </ssd:ParameterBindings>\n");
    }
    s.push_str("      </ssd:Component>\n");
    Ok(())
}

/// The tree with namespace prefixes dropped from element and attribute names
/// (`ssd:System` is `System`), as the SSD is read.
fn local(mut e: Element) -> Element {
    let strip = |n: &str| n.rsplit_once(':').map_or(n, |(_, l)| l).to_string();
    e.name = strip(&e.name);
    for (k, _) in &mut e.attributes {
        *k = strip(k);
    }
    e.children = e.children.into_iter().map(local).collect();
    e
}

/// Every descendant of `e` named `name`, depth first.
fn descendants<'a>(e: &'a Element, name: &str, out: &mut Vec<&'a Element>) {
    for c in &e.children {
        if c.name == name {
            out.push(c);
        }
        descendants(c, name, out);
    }
}

fn bindings(component: &Element) -> Result<Vec<(String, Value)>, String> {
    let mut parameters = Vec::new();
    if let Some(b) = component.child("ParameterBindings") {
        descendants(b, "Parameter", &mut parameters);
    }
    let mut out = Vec::new();
    for p in parameters {
        let name = p.attr("name").ok_or("a Parameter without name")?;
        let value = p
            .children
            .first()
            .ok_or_else(|| format!("{name}: no value"))?;
        let text = value
            .attr("value")
            .ok_or_else(|| format!("{name}: no value"))?;
        let bad = || {
            format!(
                "{}.{name}: bad value {text:?}",
                component.attr("name").unwrap_or("?")
            )
        };
        let bound = match value.name.as_str() {
            "Real" => Value::Real(text.trim().parse().map_err(|_| bad())?),
            "Integer" | "Enumeration" => Value::Integer(text.trim().parse().map_err(|_| bad())?),
            "Boolean" => Value::Boolean(match text.trim() {
                "true" | "1" => true,
                "false" | "0" => false,
                _ => return Err(bad()),
            }),
            other => return Err(format!("{name}: unsupported binding type {other}")),
        };
        out.push((name.to_string(), bound));
    }
    Ok(out)
}

/// A time attribute (0 where absent).
fn seconds(e: Option<&Element>, name: &str) -> Result<f64, String> {
    match e.and_then(|e| e.attr(name)) {
        None => Ok(0.0),
        Some(t) => t
            .trim()
            .parse()
            .map_err(|_| format!("{name}=\"{t}\" is not a number")),
    }
}

impl SystemStructure {
    /// Reads SystemStructure.ssd's text.
    pub fn parse(text: &str) -> Result<SystemStructure, String> {
        let root = local(Element::parse(text).map_err(|e| e.to_string())?);
        if root.name != "SystemStructureDescription" {
            return Err(format!(
                "root element is {}, not SystemStructureDescription",
                root.name
            ));
        }
        let system = root.child("System").ok_or("no System element")?;
        let mut components = Vec::new();
        if let Some(elements) = system.child("Elements") {
            for c in elements.children_named("Component") {
                let name = c.attr("name").ok_or("a Component without name")?;
                if let Some(t) = c.attr("type") {
                    if t != "application/x-fmu-sharedlibrary" {
                        return Err(format!("component {name}: type {t} is not an FMU"));
                    }
                }
                components.push(Component {
                    name: name.to_string(),
                    source: c
                        .attr("source")
                        .ok_or_else(|| format!("{name}: no source"))?
                        .to_string(),
                    parameters: bindings(c)?,
                });
            }
            if elements.child("System").is_some() {
                return Err("nested systems are not supported".into());
            }
        }
        let mut connections = Vec::new();
        if let Some(list) = system.child("Connections") {
            for c in list.children_named("Connection") {
                let get = |a: &str| {
                    c.attr(a)
                        .map(str::to_string)
                        .ok_or_else(|| format!("a Connection without {a}"))
                };
                connections.push(Connection {
                    from: (get("startElement")?, get("startConnector")?),
                    to: (get("endElement")?, get("endConnector")?),
                });
            }
        }
        let mut masters = Vec::new();
        if let Some(a) = system.child("Annotations") {
            descendants(a, "FixedStepMaster", &mut masters);
        }
        let experiment = root.child("DefaultExperiment");
        Ok(SystemStructure {
            name: root.attr("name").unwrap_or("system").to_string(),
            description: system.attr("description").unwrap_or("").to_string(),
            components,
            connections,
            start_time: seconds(experiment, "startTime")?,
            stop_time: seconds(experiment, "stopTime")?,
            step_size: seconds(masters.first().copied(), "stepSize")?,
        })
    }
}

/// One component's FMU unpacked in `dir`, with its modelDescription.
pub struct UnpackedFmu {
    pub dir: PathBuf,
    pub md: ModelDescription,
}

fn read_entry(
    archive: &mut zip::ZipArchive<Cursor<Vec<u8>>>,
    name: &str,
) -> Result<Vec<u8>, String> {
    let mut f = archive
        .by_name(name)
        .map_err(|_| format!("the SSP has no {name}"))?;
    let mut out = Vec::new();
    f.read_to_end(&mut out)
        .map_err(|e| format!("{name}: {e}"))?;
    Ok(out)
}

/// Reads the SSP at `path` and unpacks each component's FMU into
/// `dir/<component>/`. A folder already complete (marked by `.complete`) is used
/// as it is; otherwise it is built beside and renamed into place, so that
/// processes sharing `dir` never see a half-written FMU. Each FMU's
/// modelDescription is read as FMI 2.0 Co-Simulation ([`crate::fmi2::read`]).
pub fn open(path: &Path, dir: &Path) -> Result<(SystemStructure, Vec<UnpackedFmu>), String> {
    let bytes = fs::read(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let mut archive = zip::ZipArchive::new(Cursor::new(bytes))
        .map_err(|e| format!("{} is not an SSP (zip) file: {e}", path.display()))?;
    let ssd = read_entry(&mut archive, "SystemStructure.ssd")?;
    let structure = SystemStructure::parse(&String::from_utf8_lossy(&ssd))?;
    if !dir.join(".complete").is_file() {
        let staging = dir.with_extension(format!("tmp-{}", std::process::id()));
        let _ = fs::remove_dir_all(&staging);
        fs::create_dir_all(&staging).map_err(|e| format!("{}: {e}", staging.display()))?;
        for c in &structure.components {
            let fmu = read_entry(&mut archive, &c.source)
                .map_err(|e| format!("component {}: {e}", c.name))?;
            extract(Cursor::new(fmu), &staging.join(&c.name))
                .map_err(|e| format!("component {}: {e}", c.name))?;
        }
        fs::write(staging.join(".complete"), b"").map_err(|e| e.to_string())?;
        if let Some(parent) = dir.parent() {
            fs::create_dir_all(parent).map_err(|e| e.to_string())?;
        }
        if fs::rename(&staging, dir).is_err() {
            if !dir.join(".complete").is_file() {
                // Not another process's complete folder (renamed into place
                // whole): a leftover in the way. Replace it.
                let _ = fs::remove_dir_all(dir);
                if fs::rename(&staging, dir).is_err() && !dir.join(".complete").is_file() {
                    let _ = fs::remove_dir_all(&staging);
                    return Err(format!("cannot unpack the FMUs into {}", dir.display()));
                }
            }
            let _ = fs::remove_dir_all(&staging);
        }
    }
    let mut unpacked = Vec::new();
    for c in &structure.components {
        let cdir = dir.join(&c.name);
        let md = model_description(&cdir)
            .and_then(|text| crate::fmi2::read(&text))
            .map_err(|e| format!("component {}: {e}", c.name))?;
        unpacked.push(UnpackedFmu { dir: cdir, md });
    }
    Ok((structure, unpacked))
}

#[cfg(test)]
mod tests {
    use super::*;

    const MD: &str = r#"<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{g}"><CoSimulation modelIdentifier="m"/><ModelVariables>
  <ScalarVariable name="mass" valueReference="0" causality="parameter" variability="fixed"><Real unit="kg" start="1"/></ScalarVariable>
  <ScalarVariable name="on" valueReference="0" causality="parameter" variability="fixed"><Boolean start="false"/></ScalarVariable>
  <ScalarVariable name="n" valueReference="1" causality="parameter" variability="fixed"><Integer start="1"/></ScalarVariable>
  <ScalarVariable name="stroke" valueReference="1" causality="output"><Real unit="m"/></ScalarVariable>
  <ScalarVariable name="force" valueReference="2" causality="input"><Real unit="N" start="0"/></ScalarVariable>
</ModelVariables></fmiModelDescription>"#;

    fn system() -> SystemStructure {
        SystemStructure {
            name: "T & U".into(),
            description: "a \"test\"".into(),
            components: vec![
                Component {
                    name: "rig".into(),
                    source: "resources/m.fmu".into(),
                    parameters: vec![
                        ("mass".into(), Value::Real(40.0)),
                        ("on".into(), Value::Boolean(true)),
                        ("n".into(), Value::Integer(-3)),
                    ],
                },
                Component {
                    name: "gear".into(),
                    source: "resources/m.fmu".into(),
                    parameters: Vec::new(),
                },
            ],
            connections: vec![Connection {
                from: ("rig".into(), "stroke".into()),
                to: ("gear".into(), "force".into()),
            }],
            start_time: 0.0,
            stop_time: 0.3,
            step_size: 1e-5,
        }
    }

    #[test]
    fn what_is_written_reads_back() {
        let md = ModelDescription::read(MD).unwrap();
        let ssd = system().to_ssd(&[&md, &md]).unwrap();
        assert!(
            ssd.contains(r#"<ssv:Real value="40.0" unit="kg"/>"#),
            "{ssd}"
        );
        assert_eq!(SystemStructure::parse(&ssd).unwrap(), system());
    }

    #[test]
    fn bad_connections_and_bindings_are_refused() {
        let md = ModelDescription::read(MD).unwrap();
        let mut s = system();
        s.connections[0].to.1 = "stroke".into();
        assert_eq!(
            s.to_ssd(&[&md, &md]).unwrap_err(),
            "gear.stroke is output, not an input"
        );
        let mut s = system();
        s.components[0].parameters[0].1 = Value::Boolean(false);
        assert_eq!(
            s.to_ssd(&[&md, &md]).unwrap_err(),
            "rig.mass is a Real, not Boolean(false)"
        );
        assert!(system().to_ssd(&[&md]).is_err());
    }

    #[test]
    fn reads_components_connections_and_bindings() {
        let s = SystemStructure::parse(
            r#"<ssd:SystemStructureDescription xmlns:ssd="x" xmlns:ssv="y" name="T">
  <ssd:System name="root"><ssd:Elements>
    <ssd:Component name="rig" type="application/x-fmu-sharedlibrary" source="resources/R.fmu">
      <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues><ssv:ParameterSet><ssv:Parameters>
        <ssv:Parameter name="mass"><ssv:Real value="40.0" unit="kg"/></ssv:Parameter>
        <ssv:Parameter name="on"><ssv:Boolean value="true"/></ssv:Parameter>
      </ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>
    </ssd:Component>
    <ssd:Component name="gear" source="resources/G.fmu"/>
  </ssd:Elements>
  <ssd:Connections><ssd:Connection startElement="rig" startConnector="stroke" endElement="gear" endConnector="stroke"/></ssd:Connections>
  </ssd:System></ssd:SystemStructureDescription>"#,
        )
        .unwrap();
        assert_eq!(s.name, "T");
        assert_eq!(s.components.len(), 2);
        assert_eq!(
            s.components[0].parameters,
            vec![
                ("mass".into(), Value::Real(40.0)),
                ("on".into(), Value::Boolean(true))
            ]
        );
        assert_eq!(s.connections[0].to, ("gear".into(), "stroke".into()));
        assert_eq!((s.stop_time, s.step_size), (0.0, 0.0));
    }

    fn zip_of(entries: &[(&str, &[u8])]) -> Vec<u8> {
        use std::io::Write;
        let mut w = zip::ZipWriter::new(Cursor::new(Vec::new()));
        for (name, data) in entries {
            w.start_file(*name, zip::write::SimpleFileOptions::default())
                .unwrap();
            w.write_all(data).unwrap();
        }
        w.finish().unwrap().into_inner()
    }

    #[test]
    fn unpacks_once_and_replaces_a_leftover_folder() {
        let md = br#"<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{g}"><CoSimulation modelIdentifier="m"/><ModelVariables/></fmiModelDescription>"#;
        let fmu = zip_of(&[("modelDescription.xml", md)]);
        let ssd = br#"<ssd:SystemStructureDescription xmlns:ssd="x" name="T"><ssd:System name="root"><ssd:Elements><ssd:Component name="c" source="resources/M.fmu"/></ssd:Elements></ssd:System></ssd:SystemStructureDescription>"#;
        let ssp = zip_of(&[("SystemStructure.ssd", ssd), ("resources/M.fmu", &fmu)]);
        let root =
            std::env::temp_dir().join(format!("fmi-importer-ssp-test-{}", std::process::id()));
        let _ = fs::remove_dir_all(&root);
        fs::create_dir_all(&root).unwrap();
        let path = root.join("T.ssp");
        fs::write(&path, ssp).unwrap();
        let dir = root.join("unpacked");
        // a leftover of an interrupted unpacking, without the mark
        fs::create_dir_all(dir.join("c")).unwrap();
        fs::write(dir.join("c").join("junk"), b"x").unwrap();
        let (s, u) = open(&path, &dir).unwrap();
        assert_eq!(s.components[0].name, "c");
        assert_eq!(u[0].md.guid, "{g}");
        assert!(dir.join(".complete").is_file());
        assert!(!dir.join("c").join("junk").exists());
        // complete: used as it is
        fs::write(dir.join("c").join("kept"), b"x").unwrap();
        open(&path, &dir).unwrap();
        assert!(dir.join("c").join("kept").exists());
        fs::remove_dir_all(&root).unwrap();
    }
}
