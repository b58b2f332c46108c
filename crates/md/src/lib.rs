//! The modelDescription source (`modelDescription/FourBarLandingGear.xml`) is the
//! one place the FMU's interface is written down. This crate reads it, checks
//! what fmpy's validator would check about its structure, derives the GUID from
//! the variable table, renders the packaged XML and generates the Rust variable
//! table that the FMI layer compiles against. The same source is the FMI 3.0
//! declaration: [`fmi3`] renders its FMI 3.0 modelDescription.xml.
#![forbid(unsafe_code)]

use quick_xml::events::{BytesStart, Event};
use quick_xml::{Reader, Writer};
use std::collections::BTreeMap;
use std::fmt;

pub mod fmi3;
mod read;
pub mod tree;

pub use fmi3::{render_fmi3, Fmi3Interface};

/// The placeholder in the source that [`render`] replaces with the GUID.
pub const GUID_PLACEHOLDER: &str = "{@GUID@}";

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    String,
}

impl VarType {
    fn from_tag(tag: &str) -> Option<VarType> {
        Some(match tag {
            "Real" => VarType::Real,
            "Integer" => VarType::Integer,
            "Boolean" => VarType::Boolean,
            "String" => VarType::String,
            _ => return None,
        })
    }

    pub fn name(self) -> &'static str {
        match self {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
            VarType::String => "String",
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    pub name: String,
    pub value_reference: u32,
    pub description: String,
    /// As written in the XML, with the standard's defaults filled in.
    pub causality: String,
    pub variability: String,
    pub initial: Option<String>,
    pub var_type: VarType,
    pub start: Option<String>,
    pub unit: Option<String>,
    pub display_unit: Option<String>,
    pub min: Option<String>,
    pub max: Option<String>,
    /// The `nominal` attribute of a Real (the scale of a state for error control).
    pub nominal: Option<String>,
    /// The `declaredType` of an `<Enumeration>` variable. FMI 2.0 reads and writes
    /// enumerations with the Integer functions, so `var_type` is then `Integer`.
    pub enumeration: Option<String>,
    /// The `derivative` attribute of a Real: the 1-based index of the state it is
    /// the derivative of.
    pub derivative: Option<usize>,
}

/// An `<Enumeration>` of `<TypeDefinitions>`: its name and its items (name, value).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Enumeration {
    pub name: String,
    pub items: Vec<(String, i32)>,
}

#[derive(Clone, Debug, Default)]
pub struct ModelDescription {
    pub fmi_version: String,
    pub model_name: String,
    pub guid: String,
    pub model_identifier: String,
    /// Attributes of the `<CoSimulation>` element (capability flags).
    pub co_simulation: BTreeMap<String, String>,
    /// Attributes of the `<ModelExchange>` element, if the FMU declares one.
    pub model_exchange: Option<BTreeMap<String, String>>,
    pub number_of_event_indicators: usize,
    pub log_categories: Vec<(String, String)>,
    pub units: Vec<String>,
    pub display_units: Vec<String>,
    pub default_experiment: BTreeMap<String, String>,
    pub enumerations: Vec<Enumeration>,
    pub variables: Vec<Variable>,
    /// 1-based indices into `variables`.
    pub outputs: Vec<usize>,
    /// ModelStructure/Derivatives: one per continuous state.
    pub derivatives: Vec<usize>,
    pub initial_unknowns: Vec<usize>,
    /// The `dependencies` of each Unknown of ModelStructure, in document order.
    pub dependencies: Vec<Dependencies>,
}

/// One Unknown's `dependencies` and `dependenciesKind`.
#[derive(Clone, Debug, PartialEq)]
pub struct Dependencies {
    /// 1-based index of the unknown into `variables`.
    pub index: usize,
    /// An InitialUnknown (the dependencies of Initialization Mode).
    pub initial: bool,
    /// (index of the known, its kind); `None` without the attribute: all knowns.
    pub on: Option<Vec<(usize, String)>>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Error(pub String);

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for Error {}

fn err<T>(msg: impl Into<String>) -> Result<T, Error> {
    Err(Error(msg.into()))
}

/// `dependencies` (indices) with their `dependenciesKind` ("dependent" where none is given).
fn dependencies(
    on: Option<String>,
    kinds: Option<String>,
) -> Result<Option<Vec<(usize, String)>>, String> {
    let Some(on) = on else {
        return match kinds {
            None => Ok(None),
            Some(_) => Err("dependenciesKind without dependencies".into()),
        };
    };
    let indices = on
        .split_whitespace()
        .map(|i| {
            i.parse::<usize>()
                .map_err(|_| format!("dependency {i:?} is not an index"))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let kinds: Vec<String> = match &kinds {
        Some(k) => k.split_whitespace().map(String::from).collect(),
        None => vec!["dependent".into(); indices.len()],
    };
    if kinds.len() != indices.len() {
        return Err(format!(
            "{} dependencies but {} kinds",
            indices.len(),
            kinds.len()
        ));
    }
    Ok(Some(indices.into_iter().zip(kinds).collect()))
}

fn attributes(e: &BytesStart) -> Result<BTreeMap<String, String>, Error> {
    Ok(attributes_in_order(e)?.into_iter().collect())
}

fn attributes_in_order(e: &BytesStart) -> Result<Vec<(String, String)>, Error> {
    let mut list = Vec::new();
    for attr in e.attributes() {
        let attr = attr.map_err(|x| Error(format!("malformed attribute: {x}")))?;
        let key = String::from_utf8_lossy(attr.key.as_ref()).into_owned();
        let value = attr
            .unescape_value()
            .map_err(|x| Error(format!("attribute {key}: {x}")))?
            .into_owned();
        list.push((key, value));
    }
    Ok(list)
}

impl ModelDescription {
    /// Parses the source and checks its structure (see [`ModelDescription::check`]).
    pub fn parse(xml: &str) -> Result<ModelDescription, Error> {
        let md = ModelDescription::parse_fmi2(xml)?;
        md.check()?;
        Ok(md)
    }

    /// Reads an FMI 2.0 document into the tree, without the source's checks.
    fn parse_fmi2(xml: &str) -> Result<ModelDescription, Error> {
        let mut md = ModelDescription::default();
        let mut reader = Reader::from_str(xml);
        let mut path: Vec<String> = Vec::new();
        let mut current: Option<Variable> = None;
        loop {
            let event = reader.read_event().map_err(|e| {
                Error(format!(
                    "XML error at byte {}: {e}",
                    reader.buffer_position()
                ))
            })?;
            let (e, empty) = match &event {
                Event::Start(e) => (e, false),
                Event::Empty(e) => (e, true),
                Event::End(_) => {
                    if path.pop().as_deref() == Some("ScalarVariable") {
                        let var = current
                            .take()
                            .ok_or_else(|| Error("stray </ScalarVariable>".into()))?;
                        md.variables.push(var);
                    }
                    continue;
                }
                Event::Eof => break,
                _ => continue,
            };
            let tag = String::from_utf8_lossy(e.name().as_ref()).into_owned();
            let attrs = attributes(e)?;
            let get = |k: &str| attrs.get(k).cloned();
            let parent = path.last().map(String::as_str).unwrap_or("");
            match (parent, tag.as_str()) {
                ("", "fmiModelDescription") => {
                    md.fmi_version = get("fmiVersion").unwrap_or_default();
                    md.model_name = get("modelName").unwrap_or_default();
                    md.guid = get("guid").unwrap_or_default();
                    md.number_of_event_indicators = get("numberOfEventIndicators")
                        .map(|n| {
                            n.parse().map_err(|_| {
                                Error(format!("numberOfEventIndicators = {n:?} is not a count"))
                            })
                        })
                        .transpose()?
                        .unwrap_or(0);
                }
                ("fmiModelDescription", "ModelExchange") => md.model_exchange = Some(attrs.clone()),
                ("fmiModelDescription", "CoSimulation") => {
                    md.model_identifier = get("modelIdentifier").unwrap_or_default();
                    md.co_simulation = attrs.clone();
                }
                ("LogCategories", "Category") => md.log_categories.push((
                    get("name").unwrap_or_default(),
                    get("description").unwrap_or_default(),
                )),
                ("TypeDefinitions", "SimpleType") => md.enumerations.push(Enumeration {
                    name: get("name").unwrap_or_default(),
                    items: Vec::new(),
                }),
                ("Enumeration", "Item") => {
                    let name = get("name").unwrap_or_default();
                    let value = get("value")
                        .and_then(|v| v.parse::<i32>().ok())
                        .ok_or_else(|| {
                            Error(format!(
                                "enumeration item {name}: value missing or not an integer"
                            ))
                        })?;
                    md.enumerations
                        .last_mut()
                        .ok_or_else(|| {
                            Error(format!("enumeration item {name} outside a SimpleType"))
                        })?
                        .items
                        .push((name, value));
                }
                ("UnitDefinitions", "Unit") => md.units.push(get("name").unwrap_or_default()),
                ("Unit", "DisplayUnit") => md.display_units.push(get("name").unwrap_or_default()),
                ("fmiModelDescription", "DefaultExperiment") => {
                    md.default_experiment = attrs.clone()
                }
                ("ModelVariables", "ScalarVariable") => {
                    let name =
                        get("name").ok_or_else(|| Error("a ScalarVariable has no name".into()))?;
                    let vr = get("valueReference")
                        .and_then(|v| v.parse::<u32>().ok())
                        .ok_or_else(|| Error(format!("variable {name}: valueReference missing or not an unsigned integer")))?;
                    current = Some(Variable {
                        value_reference: vr,
                        description: get("description").unwrap_or_default(),
                        causality: get("causality").unwrap_or_else(|| "local".into()),
                        variability: get("variability").unwrap_or_else(|| "continuous".into()),
                        initial: get("initial"),
                        var_type: VarType::Real,
                        start: None,
                        unit: None,
                        display_unit: None,
                        min: None,
                        max: None,
                        nominal: None,
                        enumeration: None,
                        derivative: None,
                        name,
                    });
                }
                ("ScalarVariable", t) => {
                    let var = current
                        .as_mut()
                        .ok_or_else(|| Error(format!("<{t}> outside a ScalarVariable")))?;
                    if t == "Enumeration" {
                        var.enumeration = Some(get("declaredType").ok_or_else(|| {
                            Error(format!(
                                "variable {}: <Enumeration> needs a declaredType",
                                var.name
                            ))
                        })?);
                    }
                    let tag = if t == "Enumeration" { "Integer" } else { t };
                    var.var_type = VarType::from_tag(tag).ok_or_else(|| {
                        Error(format!(
                            "variable {}: unsupported type element <{t}>",
                            var.name
                        ))
                    })?;
                    var.start = get("start");
                    var.nominal = get("nominal");
                    var.derivative = get("derivative")
                        .map(|d| {
                            d.parse::<usize>().map_err(|_| {
                                Error(format!(
                                    "variable {}: derivative = {d:?} is not an index",
                                    var.name
                                ))
                            })
                        })
                        .transpose()?;
                    var.unit = get("unit");
                    var.display_unit = get("displayUnit");
                    var.min = get("min");
                    var.max = get("max");
                }
                ("Outputs" | "Derivatives" | "InitialUnknowns", "Unknown") => {
                    let index = get("index")
                        .and_then(|v| v.parse::<usize>().ok())
                        .ok_or_else(|| Error(format!("an {parent} Unknown has no valid index")))?;
                    match parent {
                        "Outputs" => md.outputs.push(index),
                        "Derivatives" => md.derivatives.push(index),
                        _ => md.initial_unknowns.push(index),
                    }
                    md.dependencies.push(Dependencies {
                        index,
                        initial: parent == "InitialUnknowns",
                        on: dependencies(get("dependencies"), get("dependenciesKind")).map_err(
                            |e| Error(format!("an {parent} Unknown of index {index}: {e}")),
                        )?,
                    });
                }
                _ => {}
            }
            if !empty {
                path.push(tag);
            }
        }
        Ok(md)
    }

    /// The structural rules of FMI 2.0 that a hand-edited source gets wrong:
    /// unique names and value references per type, start values where they are
    /// required and only there, Outputs and InitialUnknowns exactly as the
    /// standard defines them, units declared.
    pub fn check(&self) -> Result<(), Error> {
        if self.fmi_version != "2.0" {
            return err(format!(
                "fmiVersion is {:?}, expected \"2.0\"",
                self.fmi_version
            ));
        }
        if self.model_identifier.is_empty() {
            return err("CoSimulation has no modelIdentifier");
        }
        if let Some(me) = &self.model_exchange {
            if me.get("modelIdentifier") != Some(&self.model_identifier) {
                return err("ModelExchange and CoSimulation must share the modelIdentifier: one binary serves both");
            }
        }
        let mut names = BTreeMap::new();
        let mut refs = BTreeMap::new();
        for v in &self.variables {
            if names.insert(v.name.clone(), ()).is_some() {
                return err(format!("variable name {} is used twice", v.name));
            }
            if let Some(other) = refs.insert((v.var_type, v.value_reference), v.name.clone()) {
                return err(format!(
                    "{} and {} share the {} value reference {}",
                    other,
                    v.name,
                    v.var_type.name(),
                    v.value_reference
                ));
            }
            if v.value_reference > MAX_VALUE_REFERENCE {
                return err(format!(
                    "variable {} has value reference {}: the generated lookup tables take value references up to {MAX_VALUE_REFERENCE}",
                    v.name, v.value_reference
                ));
            }
            let needs_start = matches!(v.causality.as_str(), "parameter" | "input")
                || matches!(v.initial.as_deref(), Some("exact") | Some("approx"));
            let forbids_start = v.initial.as_deref() == Some("calculated");
            if needs_start && v.start.is_none() {
                return err(format!(
                    "variable {} ({}) needs a start value",
                    v.name, v.causality
                ));
            }
            if forbids_start && v.start.is_some() {
                return err(format!(
                    "variable {} has initial=\"calculated\" and must not have a start value",
                    v.name
                ));
            }
            if v.var_type != VarType::Real && v.variability == "continuous" {
                return err(format!(
                    "variable {} is a {} and cannot be continuous",
                    v.name,
                    v.var_type.name()
                ));
            }
            for u in v.unit.iter() {
                if !self.units.contains(u) {
                    return err(format!(
                        "variable {} uses unit {u}, which UnitDefinitions does not define",
                        v.name
                    ));
                }
            }
            for u in v.display_unit.iter() {
                if !self.display_units.contains(u) {
                    return err(format!(
                        "variable {} uses display unit {u}, which UnitDefinitions does not define",
                        v.name
                    ));
                }
            }
            if v.description.is_empty() {
                return err(format!("variable {} has no description", v.name));
            }
            if let Some(declared) = &v.enumeration {
                let Some(e) = self.enumerations.iter().find(|e| &e.name == declared) else {
                    return err(format!(
                        "variable {} is of type {declared}, which TypeDefinitions does not define",
                        v.name
                    ));
                };
                if e.items.is_empty() {
                    return err(format!("enumeration {declared} has no items"));
                }
                let start = v.start.as_deref().and_then(|x| x.parse::<i32>().ok());
                if let Some(x) = start.filter(|x| !e.items.iter().any(|(_, value)| value == x)) {
                    return err(format!(
                        "variable {} starts at {x}, which is not a value of {declared}",
                        v.name
                    ));
                }
            }
        }
        let expected_outputs: Vec<usize> = self.indices_where(|v| v.causality == "output");
        if self.outputs != expected_outputs {
            return err(format!(
                "ModelStructure/Outputs lists {:?} but the outputs are the variables {:?}",
                self.outputs, expected_outputs
            ));
        }
        let derivatives: Vec<&Variable> = self
            .derivatives
            .iter()
            .map(|&i| {
                self.variables
                    .get(i.wrapping_sub(1))
                    .filter(|v| v.derivative.is_some())
                    .ok_or_else(|| {
                        Error(format!(
                            "ModelStructure/Derivatives index {i} is not a state derivative"
                        ))
                    })
            })
            .collect::<Result<_, _>>()?;
        let states: Vec<usize> = derivatives.iter().filter_map(|v| v.derivative).collect();
        let expected_initial = self.indices_where(|v| {
            let index = self
                .variables
                .iter()
                .position(|w| std::ptr::eq(w, v))
                .map(|i| i + 1);
            let is_state_or_derivative =
                v.derivative.is_some() || index.is_some_and(|i| states.contains(&i));
            let computed = v.initial.as_deref() != Some("exact");
            (v.causality == "output" && computed)
                || v.causality == "calculatedParameter"
                || (is_state_or_derivative && computed)
        });
        if self.initial_unknowns != expected_initial {
            return err(format!(
                "ModelStructure/InitialUnknowns lists {:?} but it must be {:?} (outputs, calculated parameters, and states and derivatives that are not initial=\"exact\")",
                self.initial_unknowns, expected_initial
            ));
        }
        Ok(())
    }

    fn indices_where(&self, keep: impl Fn(&Variable) -> bool) -> Vec<usize> {
        let mut out = Vec::new();
        for (i, v) in self.variables.iter().enumerate() {
            if keep(v) {
                out.push(i + 1);
            }
        }
        out
    }

    pub fn variable(&self, name: &str) -> Option<&Variable> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// A capability flag of `<CoSimulation>`; absent means false, as in the standard.
    pub fn capability(&self, flag: &str) -> bool {
        self.co_simulation
            .get(flag)
            .map(|v| v == "true")
            .unwrap_or(false)
    }

    /// The canonical text of the interface that the GUID hashes.
    pub fn interface_text(&self) -> String {
        let mut s = format!(
            "fmi {} / {} / {}\n",
            self.fmi_version, self.model_name, self.model_identifier
        );
        for v in &self.variables {
            s.push_str(&format!(
                "{}|{}|{}|{}|{}|{}|{}|{}\n",
                v.name,
                v.value_reference,
                v.enumeration.as_deref().unwrap_or(v.var_type.name()),
                v.causality,
                v.variability,
                v.initial.as_deref().unwrap_or("-"),
                v.start.as_deref().unwrap_or("-"),
                v.unit.as_deref().unwrap_or("-"),
            ));
        }
        s
    }

    /// Deterministic GUID: 128 bits of FNV-1a over the interface text, so two
    /// builds of one interface agree and any change of the variable table
    /// changes it.
    pub fn derived_guid(&self) -> String {
        uuid_of(&self.interface_text())
    }
}

/// 128 bits of FNV-1a over `text`, written as a GUID.
fn uuid_of(text: &str) -> String {
    let hi = fnv1a64(text.as_bytes(), 0xcbf2_9ce4_8422_2325);
    let lo = fnv1a64(text.as_bytes(), 0x6c62_272e_07bb_0142);
    format!(
        "{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}",
        hi >> 32,
        (hi >> 16) & 0xffff,
        hi & 0xffff,
        lo >> 48,
        lo & 0xffff_ffff_ffff
    )
}

fn fnv1a64(bytes: &[u8], basis: u64) -> u64 {
    let mut h = basis;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// The packaged modelDescription.xml: the source with its guid placeholder
/// replaced by the derived GUID, everything else passed through unchanged but the
/// FMI 3.0 additions (VendorAnnotations' Tool [`fmi3::TOOL`], and VendorAnnotations
/// if that is all it holds), so the FMI 2.0 FMU does not change with them.
pub fn render(source: &str) -> Result<String, Error> {
    let md = ModelDescription::parse(source)?;
    if md.guid != GUID_PLACEHOLDER {
        return err(format!(
            "the source's guid must be the placeholder {GUID_PLACEHOLDER}, found {:?}",
            md.guid
        ));
    }
    let guid = md.derived_guid();
    let only_ours = tree::Element::parse(source)?
        .child("VendorAnnotations")
        .is_some_and(|va| {
            va.children
                .iter()
                .all(|t| t.attr("name") == Some(fmi3::TOOL))
        });
    let dropped = |e: &BytesStart| match e.name().as_ref() {
        b"VendorAnnotations" => only_ours,
        b"Tool" => {
            attributes(e).is_ok_and(|a| a.get("name").map(String::as_str) == Some(fmi3::TOOL))
        }
        _ => false,
    };
    // Depth inside a dropped element; then whether the whitespace after it goes too.
    let (mut skipping, mut after_drop) = (0usize, false);
    let mut reader = Reader::from_str(source);
    let mut writer = Writer::new(Vec::new());
    loop {
        let event = reader
            .read_event()
            .map_err(|e| Error(format!("XML error: {e}")))?;
        if skipping > 0 {
            match event {
                Event::Start(_) => skipping += 1,
                Event::End(_) => skipping -= 1,
                Event::Eof => return err("unbalanced XML"),
                _ => {}
            }
            after_drop = skipping == 0;
            continue;
        }
        let after = std::mem::take(&mut after_drop);
        match event {
            Event::Eof => break,
            Event::Start(e) if dropped(&e) => {
                skipping = 1;
                Ok(())
            }
            Event::Empty(e) if dropped(&e) => {
                after_drop = true;
                Ok(())
            }
            Event::Text(t) if after && t.iter().all(u8::is_ascii_whitespace) => Ok(()),
            Event::Start(e) if e.name().as_ref() == b"fmiModelDescription" => {
                let mut out = BytesStart::new("fmiModelDescription");
                for (key, value) in attributes(&e)? {
                    let value = if key == "guid" { guid.clone() } else { value };
                    out.push_attribute((key.as_str(), value.as_str()));
                }
                writer.write_event(Event::Start(out))
            }
            // The source's comment explains the placeholder; the package has none.
            Event::Comment(_) => Ok(()),
            other => writer.write_event(other),
        }
        .map_err(|e| Error(format!("writing XML: {e}")))?;
    }
    String::from_utf8(writer.into_inner())
        .map_err(|e| Error(format!("rendered XML is not UTF-8: {e}")))
}

/// The whole build script of a model crate: reads its modelDescription source
/// (`source`, relative to the crate's manifest folder), checks it, and writes the
/// generated variable table to `$OUT_DIR/{out_name}`, for the crate to `include!`.
/// It panics with the reason, which is how a build script fails.
pub fn build_variable_table(source: &str, out_name: &str) {
    let var = |name: &str| {
        std::env::var(name).unwrap_or_else(|_| panic!("cargo sets {name} for build scripts"))
    };
    let source = std::path::Path::new(&var("CARGO_MANIFEST_DIR")).join(source);
    println!("cargo:rerun-if-changed={}", source.display());
    let xml = std::fs::read_to_string(&source)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", source.display()));
    let md = ModelDescription::parse(&xml).unwrap_or_else(|e| panic!("{}: {e}", source.display()));
    let out = std::path::Path::new(&var("OUT_DIR")).join(out_name);
    // A declaration with an FMI 3.0 interface also gives the fmi3 layer its facts.
    let fmi3 = fmi3::Fmi3Interface::parse(&xml).ok();
    std::fs::write(&out, generate_rust_with(&md, fmi3.as_ref()))
        .unwrap_or_else(|e| panic!("cannot write {}: {e}", out.display()));
}

/// Rust identifier for a variable name: `k_s` -> `KS`, `forceLaw` -> `ForceLaw`.
pub fn rust_ident(name: &str) -> String {
    let mut out = String::new();
    for part in name.split(|c: char| !c.is_ascii_alphanumeric()) {
        let mut chars = part.chars();
        if let Some(c) = chars.next() {
            out.extend(c.to_uppercase());
            out.push_str(chars.as_str());
        }
    }
    out
}

/// Largest value reference [`ModelDescription::check`] accepts: the generated lookup is a table
/// per type indexed by value reference.
pub const MAX_VALUE_REFERENCE: u32 = 4095;

/// Generates the variable table for the FMI layer (crate `fmi2`): an enum with one
/// variant per variable, and its `impl fmi2::vars::Variable` holding the table (value
/// reference, type, causality, variability, start value), the GUID and the capability
/// flags.
pub fn generate_rust(md: &ModelDescription) -> String {
    generate_rust_with(md, None)
}

/// [`generate_rust`], with the FMI 3.0 facts of `fmi3` (token, event indicators,
/// enumerations) when the declaration has an FMI 3.0 interface.
pub fn generate_rust_with(md: &ModelDescription, fmi3: Option<&fmi3::Fmi3Interface>) -> String {
    let mut s = String::new();
    s.push_str(
        "// @generated by landing-gear-md from the modelDescription source: do not edit.\n\n",
    );
    s.push_str("#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]\npub enum Var {\n");
    for v in &md.variables {
        s.push_str(&format!(
            "    /// {} ({}, {})\n    {},\n",
            v.description,
            v.causality,
            v.variability,
            rust_ident(&v.name)
        ));
    }
    s.push_str("}\n\n");
    s.push_str("pub const VARIABLES: &[fmi2::vars::VarInfo<Var>] = &[\n");
    for v in &md.variables {
        let start = match (&v.start, v.var_type) {
            (None, _) => "None".to_string(),
            (Some(x), VarType::Real) => format!("Real({})", float_literal(x)),
            (Some(x), VarType::Integer) => format!("Integer({x})"),
            (Some(x), VarType::Boolean) => format!("Boolean({})", x == "true" || x == "1"),
            (Some(x), VarType::String) => format!("String({x:?})"),
        };
        s.push_str(&format!(
            "    fmi2::vars::VarInfo {{ var: Var::{}, name: {:?}, vr: {}, ty: fmi2::vars::VarType::{}, causality: fmi2::vars::Causality::{}, variability: fmi2::vars::Variability::{}, start: fmi2::vars::Start::{}, bounds: {} }},\n",
            rust_ident(&v.name),
            v.name,
            v.value_reference,
            v.var_type.name(),
            rust_ident(&v.causality),
            rust_ident(&v.variability),
            start,
            bounds_literal(v)
        ));
    }
    s.push_str("];\n\n");
    // One table per type, indexed by value reference: the lookup on the path of every
    // fmi2GetReal/fmi2SetReal is a bounds check and a load.
    let len = md
        .variables
        .iter()
        .map(|v| v.value_reference as usize + 1)
        .max()
        .unwrap_or(0);
    let types = [
        VarType::Real,
        VarType::Integer,
        VarType::Boolean,
        VarType::String,
    ];
    for ty in types {
        let mut table = vec!["None".to_string(); len];
        for v in md.variables.iter().filter(|v| v.var_type == ty) {
            table[v.value_reference as usize] = format!("Some(Var::{})", rust_ident(&v.name));
        }
        s.push_str(&format!(
            "static {}_BY_VR: [Option<Var>; {len}] = [{}];\n",
            ty.name().to_uppercase(),
            table.join(", ")
        ));
    }
    let flag = |name: &str| md.capability(name);
    let me_flag = |name: &str| {
        md.model_exchange
            .as_ref()
            .and_then(|me| me.get(name))
            .is_some_and(|v| v == "true")
    };
    let both = |name: &str| {
        if md.model_exchange.is_some() && me_flag(name) != flag(name) {
            panic!(
                "{name} must be the same in ModelExchange and CoSimulation: one binary serves both"
            );
        }
        flag(name)
    };
    s.push_str("\nimpl fmi2::vars::Variable for Var {\n");
    s.push_str(&format!(
        "    const GUID: &'static str = {:?};\n",
        md.derived_guid()
    ));
    s.push_str(&format!(
        "    const MODEL_IDENTIFIER: &'static str = {:?};\n",
        md.model_identifier
    ));
    s.push_str("    const CAPABILITIES: fmi2::vars::Capabilities = fmi2::vars::Capabilities {\n");
    s.push_str(&format!(
        "        provides_model_exchange: {},\n",
        md.model_exchange.is_some()
    ));
    for (field, name) in [
        ("can_get_and_set_fmu_state", "canGetAndSetFMUstate"),
        ("can_serialize_fmu_state", "canSerializeFMUstate"),
        (
            "provides_directional_derivative",
            "providesDirectionalDerivative",
        ),
    ] {
        s.push_str(&format!("        {field}: {},\n", both(name)));
    }
    for (field, name) in [
        ("can_interpolate_inputs", "canInterpolateInputs"),
        (
            "can_handle_variable_communication_step_size",
            "canHandleVariableCommunicationStepSize",
        ),
    ] {
        s.push_str(&format!("        {field}: {},\n", flag(name)));
    }
    s.push_str(&format!(
        "        max_output_derivative_order: {},\n",
        md.co_simulation
            .get("maxOutputDerivativeOrder")
            .map(String::as_str)
            .unwrap_or("0")
    ));
    s.push_str(&format!(
        "        number_of_event_indicators: {},\n",
        md.number_of_event_indicators
    ));
    s.push_str(&format!(
        "        number_of_continuous_states: {},\n",
        md.derivatives.len()
    ));
    s.push_str("    };\n");
    s.push_str("    const LOG_CATEGORIES: &'static [&'static str] = &[");
    for (name, _) in &md.log_categories {
        s.push_str(&format!("{name:?}, "));
    }
    s.push_str("];\n");
    if let Some(i) = fmi3 {
        let list = |vrs: Vec<u32>| {
            let vrs: Vec<String> = vrs.iter().map(u32::to_string).collect();
            vrs.join(", ")
        };
        s.push_str(&format!(
            "    const INSTANTIATION_TOKEN: &'static str = {:?};\n    const EVENT_INDICATORS: &'static [u32] = &[{}];\n    const ENUMERATIONS: &'static [u32] = &[{}];\n",
            i.instantiation_token,
            list(i.event_indicators.iter().map(|e| e.value_reference).collect()),
            list(md.variables.iter().filter(|v| v.enumeration.is_some()).map(|v| v.value_reference).collect()),
        ));
        s.push_str(&dependencies_table(md, i));
    }
    s.push_str("    const TABLE: &'static [fmi2::vars::VarInfo<Var>] = VARIABLES;\n");
    // The states' nominal values, in the order of ModelStructure/Derivatives (1 if none).
    let nominals: Vec<String> = md
        .derivatives
        .iter()
        .filter_map(|&i| md.variables.get(i - 1)?.derivative)
        .map(|state| {
            let nominal = md.variables[state - 1].nominal.as_deref();
            float_literal(nominal.unwrap_or("1"))
        })
        .collect();
    s.push_str(&format!(
        "    const NOMINALS: &'static [f64] = &[{}];\n\n",
        nominals.join(", ")
    ));
    s.push_str("    #[inline]\n    fn index(self) -> usize {\n        // VARIABLES is in declaration order, so the discriminant is the index.\n        self as usize\n    }\n\n");
    s.push_str("    #[inline]\n    fn lookup(ty: fmi2::vars::VarType, vr: u32) -> Option<Var> {\n        let table: &[Option<Var>] = match ty {\n");
    for ty in types {
        s.push_str(&format!(
            "            fmi2::vars::VarType::{} => &{}_BY_VR,\n",
            ty.name(),
            ty.name().to_uppercase()
        ));
    }
    s.push_str(
        "        };\n        table.get(usize::try_from(vr).ok()?).copied().flatten()\n    }\n}\n",
    );
    s
}

/// `const DEPENDENCIES` of the FMI 3.0 layer (fmi3GetVariableDependencies): each
/// unknown of ModelStructure and the event indicators, by value reference, with
/// each known's fmi3DependencyKind.
fn dependencies_table(md: &ModelDescription, i: &fmi3::Fmi3Interface) -> String {
    let vr = |index: usize| md.variables[index - 1].value_reference;
    let entry = |vr: u32, initial: bool, on: Vec<(u32, &str)>| {
        let pairs: Vec<String> = on
            .iter()
            .map(|&(known, kind)| {
                let code = fmi3::dependency_kind(kind)
                    .unwrap_or_else(|| panic!("dependenciesKind {kind:?} is not one of FMI's"));
                format!("({known}, {code})")
            })
            .collect();
        format!(
            "        fmi2::vars::Dependencies {{ vr: {vr}, initial: {initial}, on: &[{}] }},\n",
            pairs.join(", ")
        )
    };
    // Without a `dependencies` attribute an unknown depends on every known: the time,
    // the inputs and the continuous states, and in Initialization Mode the parameters.
    let states: Vec<usize> = md
        .derivatives
        .iter()
        .filter_map(|&d| md.variables.get(d - 1)?.derivative)
        .collect();
    let every_known = |initial: bool| -> Vec<(u32, &str)> {
        let mut knowns: Vec<u32> = md
            .variables
            .iter()
            .enumerate()
            .filter(|(j, v)| {
                v.causality == "input"
                    || states.contains(&(j + 1))
                    || (initial && v.causality == "parameter" && v.variability != "constant")
            })
            .map(|(_, v)| v.value_reference)
            .chain([fmi3::TIME_VALUE_REFERENCE])
            .collect();
        knowns.sort_unstable();
        knowns.into_iter().map(|k| (k, "dependent")).collect()
    };
    let mut s = String::from("    const DEPENDENCIES: &'static [fmi2::vars::Dependencies] = &[\n");
    for d in &md.dependencies {
        let on = match &d.on {
            Some(on) => on.iter().map(|(k, kind)| (vr(*k), kind.as_str())).collect(),
            None => every_known(d.initial),
        };
        s.push_str(&entry(vr(d.index), d.initial, on));
    }
    for e in &i.event_indicators {
        let on = match &e.dependencies {
            Some(on) => on
                .iter()
                .enumerate()
                .map(|(j, &k)| {
                    (
                        k,
                        e.dependencies_kind
                            .as_ref()
                            .map_or("dependent", |kinds| kinds[j].as_str()),
                    )
                })
                .collect(),
            None => every_known(false),
        };
        s.push_str(&entry(e.value_reference, false, on));
    }
    s.push_str("    ];\n");
    s
}

/// The `bounds` of a variable's generated `VarInfo`: `Some` for a Real or Integer that
/// declares `min` or `max` (the other side infinite), which the layer enforces on every set.
fn bounds_literal(v: &Variable) -> String {
    if !matches!(v.var_type, VarType::Real | VarType::Integer)
        || (v.min.is_none() && v.max.is_none())
    {
        return "None".into();
    }
    let side = |x: &Option<String>, none: &str| {
        x.as_deref().map_or_else(|| none.to_string(), float_literal)
    };
    format!(
        "Some(&fmi2::vars::Bounds {{ min: {}, max: {}, unit: {:?} }})",
        side(&v.min, "f64::NEG_INFINITY"),
        side(&v.max, "f64::INFINITY"),
        // A dimensionless unit "1" is no unit in a message ("liftFactor = 1.5").
        v.unit.as_deref().filter(|&u| u != "1").unwrap_or("")
    )
}

fn float_literal(x: &str) -> String {
    if x.contains(['.', 'e', 'E']) {
        format!("{x}_f64")
    } else {
        format!("{x}.0_f64")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SOURCE: &str = include_str!("../../../modelDescription/FourBarLandingGear.xml");

    /// The states' nominals come from their `nominal` attributes, in state order, 1 if none.
    #[test]
    fn the_state_nominals_are_the_xmls() {
        let rig = include_str!("../../../modelDescription/DropTestRig.xml");
        let v_without = rig.replacen(
            "<Real unit=\"m/s\" nominal=\"1\"/>",
            "<Real unit=\"m/s\"/>",
            1,
        );
        let z_scaled = v_without.replacen("nominal=\"0.1\"", "nominal=\"0.25\"", 1);
        let code = generate_rust(&ModelDescription::parse(&z_scaled).unwrap());
        assert!(code
            .contains("const NOMINALS: &'static [f64] = &[0.25_f64, 1.0_f64, 0.1_f64, 1.0_f64];"));
        let gear = generate_rust(&ModelDescription::parse(SOURCE).unwrap());
        assert!(gear.contains("const NOMINALS: &'static [f64] = &[];"));
    }

    #[test]
    fn the_source_parses_and_passes_the_structure_checks() {
        let md = ModelDescription::parse(SOURCE).unwrap();
        assert_eq!(md.model_identifier, "FourBarLandingGear");
        assert_eq!(md.variables.len(), 30);
        for cat in ["logEvents", "logStatusWarning", "logStatusError", "logAll"] {
            assert!(md.log_categories.iter().any(|(n, _)| n == cat), "{cat}");
        }
    }

    #[test]
    fn guid_is_deterministic_and_follows_the_interface() {
        let md = ModelDescription::parse(SOURCE).unwrap();
        let g = md.derived_guid();
        assert_eq!(g, ModelDescription::parse(SOURCE).unwrap().derived_guid());
        assert_eq!(g.len(), 38);
        let changed = SOURCE.replace("start=\"0.24\"", "start=\"0.25\"");
        assert_ne!(g, ModelDescription::parse(&changed).unwrap().derived_guid());
        let renamed = SOURCE.replace("name=\"stiffness\"", "name=\"tangentStiffness\"");
        assert_ne!(g, ModelDescription::parse(&renamed).unwrap().derived_guid());
    }

    #[test]
    fn render_fills_in_the_guid_and_keeps_everything_else() {
        let out = render(SOURCE).unwrap();
        let md = ModelDescription::parse(&out).unwrap();
        let src = ModelDescription::parse(SOURCE).unwrap();
        assert_eq!(md.guid, src.derived_guid());
        assert_eq!(md.variables, src.variables);
        assert!(!out.contains(GUID_PLACEHOLDER));
    }

    #[test]
    fn structure_errors_are_explained() {
        let missing_output = SOURCE.replacen(
            "<Unknown index=\"20\" dependencies=\"7 8\" dependenciesKind=\"dependent dependent\"/>\n      <Unknown index=\"22\"",
            "<Unknown index=\"22\"",
            1,
        );
        let e = ModelDescription::parse(&missing_output).unwrap_err();
        assert!(e.0.contains("Outputs"), "{e}");
        let dup = SOURCE.replace("valueReference=\"2\"", "valueReference=\"1\"");
        assert!(ModelDescription::parse(&dup)
            .unwrap_err()
            .0
            .contains("share the Real value reference 1"));
        let huge = SOURCE.replace("valueReference=\"2\"", "valueReference=\"4096\"");
        assert!(ModelDescription::parse(&huge)
            .unwrap_err()
            .0
            .contains("value references up to 4095"));
        let no_start = SOURCE.replace(
            "<Real unit=\"kg\" min=\"0\" start=\"40\"/>",
            "<Real unit=\"kg\" min=\"0\"/>",
        );
        assert!(ModelDescription::parse(&no_start)
            .unwrap_err()
            .0
            .contains("mass (input) needs a start value"));
        let bad_unit = SOURCE.replace(
            "<Real unit=\"N/m\" min=\"2.2250738585072014e-308\" start=\"100000\"/>",
            "<Real unit=\"lbf/in\" start=\"100000\"/>",
        );
        assert!(ModelDescription::parse(&bad_unit)
            .unwrap_err()
            .0
            .contains("lbf/in"));
        let undeclared = SOURCE.replace("declaredType=\"ForceLaw\"", "declaredType=\"Law\"");
        assert!(ModelDescription::parse(&undeclared)
            .unwrap_err()
            .0
            .contains("forceLaw is of type Law, which TypeDefinitions does not define"));
        let off_list = SOURCE.replace(
            "<Enumeration declaredType=\"ForceLaw\" start=\"1\"/>",
            "<Enumeration declaredType=\"ForceLaw\" start=\"3\"/>",
        );
        assert!(ModelDescription::parse(&off_list)
            .unwrap_err()
            .0
            .contains("forceLaw starts at 3, which is not a value of ForceLaw"));
    }

    #[test]
    fn enumerations_are_read_as_integers_with_their_items() {
        let md = ModelDescription::parse(SOURCE).unwrap();
        let law = md.variable("forceLaw").unwrap();
        assert_eq!(law.var_type, VarType::Integer);
        assert_eq!(law.enumeration.as_deref(), Some("ForceLaw"));
        let items = &md
            .enumerations
            .iter()
            .find(|e| e.name == "ForceLaw")
            .unwrap()
            .items;
        assert_eq!(items, &[("exact".to_string(), 1), ("paper".to_string(), 2)]);
    }

    #[test]
    fn identifiers() {
        assert_eq!(rust_ident("k_s"), "KS");
        assert_eq!(rust_ident("forceLaw"), "ForceLaw");
        assert_eq!(rust_ident("L0"), "L0");
        assert_eq!(rust_ident("calculatedParameter"), "CalculatedParameter");
        assert_eq!(rust_ident("der(z)"), "DerZ");
    }
}
