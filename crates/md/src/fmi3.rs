//! The FMI 3.0 modelDescription.xml, rendered from the model's one declaration:
//! the FMI 2.0 modelDescription source. Generic: nothing here names a model or a
//! variable, so a variable added to a declaration appears in both versions.
//!
//! What FMI 3.0 needs and FMI 2.0 cannot say lives in the declaration's
//! `<VendorAnnotations><Tool name="fourbar-landing-gear">` (which the FMI 2.0
//! render drops, see [`crate::render`]): one `<EventIndicator name valueReference
//! description unit dependencies dependenciesKind/>` per event indicator, because
//! FMI 3.0 reads event indicators as Float64 variables (dependencies and the value
//! reference are value references, as everywhere in FMI 3.0).
//!
//! The rest is derived:
//! - the independent variable `time`, value reference 0 (FMI 3.0 requires exactly
//!   one independent variable; 0 as in the Reference-FMUs, refused if taken);
//! - the capability flags from FMI 2.0's ([`FLAGS`]), with
//!   `providesAdjointDerivatives` = `providesDirectionalDerivatives` (the layer
//!   gives the transpose of the directional derivatives), and
//!   `hasEventMode` only for a model whose conditions can change inside a
//!   Co-Simulation step ([`has_event_mode`]);
//! - `instantiationToken` hashed like the FMI 2.0 GUID from the FMI 3.0 interface.
use crate::tree::Element;
use crate::{err, Error, ModelDescription, GUID_PLACEHOLDER};

/// The `<Tool name>` of the declaration's VendorAnnotations that holds the FMI 3.0
/// additions.
pub const TOOL: &str = "fourbar-landing-gear";
/// Value reference of the independent variable `time`.
pub const TIME_VALUE_REFERENCE: u32 = 0;
pub const TIME_NAME: &str = "time";

/// How an FMI 2.0 capability attribute of `<ModelExchange>`/`<CoSimulation>`
/// becomes FMI 3.0's.
#[derive(Clone, Copy, Debug)]
pub enum Flag {
    Same,
    Renamed(&'static str),
    /// The FMI 3.0 flag says the opposite.
    Negated(&'static str),
    /// FMI 3.0 has no such flag.
    Dropped,
}

/// Every FMI 2.0 capability attribute the renderer knows; another one in a
/// declaration is an error, not a silently lost flag.
pub const FLAGS: &[(&str, Flag)] = &[
    ("modelIdentifier", Flag::Same),
    ("needsExecutionTool", Flag::Same),
    ("canBeInstantiatedOnlyOncePerProcess", Flag::Same),
    (
        "canGetAndSetFMUstate",
        Flag::Renamed("canGetAndSetFMUState"),
    ),
    (
        "canSerializeFMUstate",
        Flag::Renamed("canSerializeFMUState"),
    ),
    (
        "providesDirectionalDerivative",
        Flag::Renamed("providesDirectionalDerivatives"),
    ),
    (
        "completedIntegratorStepNotNeeded",
        Flag::Negated("needsCompletedIntegratorStep"),
    ),
    ("canHandleVariableCommunicationStepSize", Flag::Same),
    ("maxOutputDerivativeOrder", Flag::Same),
    // FMI 3.0 has no input derivatives (inputs change in Intermediate Update Mode).
    ("canInterpolateInputs", Flag::Dropped),
    ("canRunAsynchronuously", Flag::Dropped),
    // FMI 3.0 has no memory callbacks.
    ("canNotUseMemoryManagementFunctions", Flag::Dropped),
];

/// An event indicator as FMI 3.0 sees it: a local continuous Float64.
#[derive(Clone, Debug, PartialEq)]
pub struct EventIndicator {
    pub name: String,
    pub value_reference: u32,
    pub description: String,
    pub unit: Option<String>,
    /// Value references of the knowns it depends on; `None`: all of them.
    pub dependencies: Option<Vec<u32>>,
    pub dependencies_kind: Option<Vec<String>>,
}

/// The fmi3DependencyKind of a `dependenciesKind` word (FMI 2.0's five are FMI 3.0's).
pub fn dependency_kind(kind: &str) -> Option<u32> {
    Some(match kind {
        "constant" => 1,
        "fixed" => 2,
        "tunable" => 3,
        "discrete" => 4,
        "dependent" => 5,
        _ => return None,
    })
}

/// What the FMI 3.0 FMU adds to the FMI 2.0 interface of a declaration.
#[derive(Clone, Debug)]
pub struct Fmi3Interface {
    pub md: ModelDescription,
    pub instantiation_token: String,
    /// In the order of `fmi3GetEventIndicators`.
    pub event_indicators: Vec<EventIndicator>,
    pub has_event_mode: bool,
}

/// `hasEventMode` of a Co-Simulation FMU: true when a condition can change inside
/// a step with the inputs held, i.e. the model has continuous states and event
/// indicators. A model without states (the two gears) computes its flags from the
/// inputs at each communication point, so there is no event inside a step to
/// report; a model without event indicators (the drop rig) has no conditions.
pub fn has_event_mode(md: &ModelDescription) -> bool {
    !md.derivatives.is_empty() && md.number_of_event_indicators > 0
}

impl Fmi3Interface {
    /// Reads and checks a declaration (the FMI 2.0 checks of
    /// [`ModelDescription::parse`] and the FMI 3.0 additions').
    pub fn parse(source: &str) -> Result<Fmi3Interface, Error> {
        let md = ModelDescription::parse(source)?;
        let root = Element::parse(source)?;
        let event_indicators = tool_annotation(&root)
            .map(|tool| {
                tool.children
                    .iter()
                    .map(event_indicator)
                    .collect::<Result<Vec<_>, _>>()
            })
            .transpose()?
            .unwrap_or_default();
        if event_indicators.len() != md.number_of_event_indicators {
            return err(format!(
                "numberOfEventIndicators is {} but VendorAnnotations/Tool[@name={TOOL}] declares {} EventIndicator variables: FMI 3.0 reads each as a variable",
                md.number_of_event_indicators,
                event_indicators.len()
            ));
        }
        let mut interface = Fmi3Interface {
            has_event_mode: has_event_mode(&md),
            md,
            instantiation_token: String::new(),
            event_indicators,
        };
        interface.check()?;
        interface.instantiation_token = crate::uuid_of(&interface.interface_text());
        Ok(interface)
    }

    fn check(&self) -> Result<(), Error> {
        let mut seen: Vec<(u32, &str)> = vec![(TIME_VALUE_REFERENCE, TIME_NAME)];
        let names = self
            .md
            .variables
            .iter()
            .map(|v| (v.value_reference, &v.name));
        let indicators = self
            .event_indicators
            .iter()
            .map(|e| (e.value_reference, &e.name));
        for (vr, name) in names.chain(indicators) {
            if let Some((_, other)) = seen.iter().find(|(r, n)| *r == vr || *n == name) {
                return err(format!(
                    "{name} (value reference {vr}) clashes with {other}: FMI 3.0 needs unique names and value references across all types ({TIME_NAME} is {TIME_VALUE_REFERENCE})"
                ));
            }
            seen.push((vr, name));
        }
        for e in &self.event_indicators {
            if let Some(u) = &e.unit {
                if !self.md.units.contains(u) {
                    return err(format!(
                        "event indicator {} uses unit {u}, which UnitDefinitions does not define",
                        e.name
                    ));
                }
            }
            for vr in e.dependencies.iter().flatten() {
                if !self.md.variables.iter().any(|v| v.value_reference == *vr) {
                    return err(format!(
                        "event indicator {} depends on value reference {vr}, which no variable has",
                        e.name
                    ));
                }
            }
            let lengths = (
                e.dependencies.as_ref().map(Vec::len),
                e.dependencies_kind.as_ref().map(Vec::len),
            );
            if matches!(lengths, (None, Some(_))) || matches!(lengths, (Some(a), Some(b)) if a != b)
            {
                return err(format!(
                    "event indicator {}: dependenciesKind needs one kind per dependency",
                    e.name
                ));
            }
        }
        Ok(())
    }

    /// The text the instantiation token hashes: the FMI 2.0 interface text as
    /// FMI 3.0, with the variables FMI 3.0 adds.
    pub fn interface_text(&self) -> String {
        let mut s = self.md.interface_text().replacen(
            &format!("fmi {} /", self.md.fmi_version),
            "fmi 3.0 /",
            1,
        );
        s.push_str(&format!(
            "{TIME_NAME}|{TIME_VALUE_REFERENCE}|Float64|independent|continuous|-|-|-\n"
        ));
        for e in &self.event_indicators {
            s.push_str(&format!(
                "{}|{}|Float64|local|continuous|calculated|-|{}\n",
                e.name,
                e.value_reference,
                e.unit.as_deref().unwrap_or("-")
            ));
        }
        s
    }
}

fn tool_annotation(root: &Element) -> Option<&Element> {
    root.child("VendorAnnotations")?
        .children_named("Tool")
        .find(|t| t.attr("name") == Some(TOOL))
}

fn value_references(list: &str, what: &str) -> Result<Vec<u32>, Error> {
    list.split_whitespace()
        .map(|x| {
            x.parse::<u32>()
                .map_err(|_| Error(format!("{what}: {x:?} is not a value reference")))
        })
        .collect()
}

fn event_indicator(e: &Element) -> Result<EventIndicator, Error> {
    if e.name != "EventIndicator" {
        return err(format!(
            "<{}> in VendorAnnotations/Tool[@name={TOOL}]: only EventIndicator is known",
            e.name
        ));
    }
    let name = e
        .attr("name")
        .ok_or_else(|| Error("an EventIndicator has no name".into()))?
        .to_string();
    let value_reference = e
        .attr("valueReference")
        .and_then(|v| v.parse().ok())
        .ok_or_else(|| Error(format!("event indicator {name}: no valid valueReference")))?;
    let description = e
        .attr("description")
        .filter(|d| !d.is_empty())
        .ok_or_else(|| Error(format!("event indicator {name} has no description")))?
        .to_string();
    let dependencies = e
        .attr("dependencies")
        .map(|d| value_references(d, &format!("event indicator {name}")))
        .transpose()?;
    Ok(EventIndicator {
        value_reference,
        description,
        unit: e.attr("unit").map(str::to_string),
        dependencies,
        dependencies_kind: e
            .attr("dependenciesKind")
            .map(|k| k.split_whitespace().map(str::to_string).collect()),
        name,
    })
}

/// The FMI 3.0 modelDescription.xml of a declaration (the FMI 2.0 source with its
/// GUID placeholder).
pub fn render_fmi3(source: &str) -> Result<String, Error> {
    let interface = Fmi3Interface::parse(source)?;
    let root = Element::parse(source)?;
    if root.attr("guid") != Some(GUID_PLACEHOLDER) {
        return err(format!(
            "the source's guid must be the placeholder {GUID_PLACEHOLDER}"
        ));
    }
    Ok(Renderer {
        interface: &interface,
        root: &root,
    }
    .document()?
    .to_document())
}

struct Renderer<'a> {
    interface: &'a Fmi3Interface,
    root: &'a Element,
}

impl Renderer<'_> {
    fn document(&self) -> Result<Element, Error> {
        let mut out = Element::new("fmiModelDescription")
            .with("fmiVersion", "3.0")
            .with("modelName", &self.interface.md.model_name)
            .with("instantiationToken", &self.interface.instantiation_token);
        for (k, v) in &self.root.attributes {
            match k.as_str() {
                "fmiVersion" | "modelName" | "guid" | "numberOfEventIndicators" => {}
                _ => out.attributes.push((k.clone(), v.clone())),
            }
        }
        let mut annotations = Element::new("Annotations");
        for child in &self.root.children {
            match child.name.as_str() {
                "ModelExchange" | "CoSimulation" => out.children.push(self.interface_type(child)?),
                "UnitDefinitions" | "LogCategories" | "DefaultExperiment" => {
                    out.children.push(child.clone())
                }
                "TypeDefinitions" => out.children.push(type_definitions(child)?),
                "VendorAnnotations" => {
                    for tool in child
                        .children
                        .iter()
                        .filter(|t| t.attr("name") != Some(TOOL))
                    {
                        let mut a = Element::new("Annotation")
                            .with("type", tool.attr("name").unwrap_or_default());
                        a.children = tool.children.clone();
                        annotations.children.push(a);
                    }
                }
                "ModelVariables" => out.children.push(self.model_variables(child)?),
                "ModelStructure" => out.children.push(self.model_structure(child)?),
                other => return err(format!("<{other}> has no FMI 3.0 rendering")),
            }
        }
        if !annotations.children.is_empty() {
            out.children.push(annotations);
        }
        Ok(out)
    }

    fn interface_type(&self, fmi2: &Element) -> Result<Element, Error> {
        let me = fmi2.name == "ModelExchange";
        let mut out = Element::new(&fmi2.name);
        let mut directional = "false".to_string();
        for (k, v) in &fmi2.attributes {
            let Some((_, flag)) = FLAGS.iter().find(|(name, _)| name == k) else {
                return err(format!(
                    "{}/@{k} has no FMI 3.0 counterpart in md::fmi3::FLAGS",
                    fmi2.name
                ));
            };
            match flag {
                Flag::Same => out.attributes.push((k.clone(), v.clone())),
                Flag::Renamed(to) => out.attributes.push((to.to_string(), v.clone())),
                Flag::Negated(to) => out
                    .attributes
                    .push((to.to_string(), (v != "true").to_string())),
                Flag::Dropped => {}
            }
            if k == "providesDirectionalDerivative" {
                directional = v.clone();
            }
        }
        out.attributes
            .push(("providesAdjointDerivatives".into(), directional));
        if !me {
            out.attributes.extend([
                (
                    "hasEventMode".to_string(),
                    self.interface.has_event_mode.to_string(),
                ),
                ("providesIntermediateUpdate".into(), "false".into()),
                ("mightReturnEarlyFromDoStep".into(), "false".into()),
            ]);
        }
        Ok(out)
    }

    /// value reference of the variable at an FMI 2.0 index (1-based).
    fn vr_of_index(&self, index: &str) -> Result<u32, Error> {
        index
            .parse::<usize>()
            .ok()
            .and_then(|i| self.interface.md.variables.get(i.checked_sub(1)?))
            .map(|v| v.value_reference)
            .ok_or_else(|| Error(format!("index {index:?} names no variable")))
    }

    fn model_variables(&self, fmi2: &Element) -> Result<Element, Error> {
        let mut out = Element::new("ModelVariables");
        out.children.push(
            Element::new("Float64")
                .with("name", TIME_NAME)
                .with("valueReference", TIME_VALUE_REFERENCE.to_string())
                .with("causality", "independent")
                .with("variability", "continuous")
                .with("description", "Simulation time"),
        );
        for (sv, v) in fmi2
            .children_named("ScalarVariable")
            .zip(&self.interface.md.variables)
        {
            let [ty] = sv.children.as_slice() else {
                return err(format!(
                    "variable {} needs exactly one type element",
                    v.name
                ));
            };
            let tag = match ty.name.as_str() {
                "Real" => "Float64",
                "Integer" => "Int32",
                "Boolean" => "Boolean",
                "String" => "String",
                "Enumeration" => "Enumeration",
                other => return err(format!("variable {}: type <{other}>", v.name)),
            };
            // causality and variability always written: FMI 3.0's default
            // variability is not continuous for every type.
            let mut el = Element::new(tag)
                .with("name", &v.name)
                .with("valueReference", v.value_reference.to_string())
                .with("causality", &v.causality)
                .with("variability", &v.variability);
            for (k, val) in &sv.attributes {
                match k.as_str() {
                    "name" | "valueReference" | "causality" | "variability" => {}
                    "description" | "initial" | "canHandleMultipleSetPerTimeInstant" => {
                        el.attributes.push((k.clone(), val.clone()))
                    }
                    other => {
                        return err(format!(
                            "variable {}: ScalarVariable/@{other} has no FMI 3.0 rendering",
                            v.name
                        ))
                    }
                }
            }
            for (k, val) in &ty.attributes {
                match (k.as_str(), tag) {
                    ("derivative", _) => el
                        .attributes
                        .push((k.clone(), self.vr_of_index(val)?.to_string())),
                    ("start", "String") => el
                        .children
                        .push(Element::new("Start").with("value", val.as_str())),
                    _ => el.attributes.push((k.clone(), val.clone())),
                }
            }
            out.children.push(el);
        }
        for e in &self.interface.event_indicators {
            let mut el = Element::new("Float64")
                .with("name", &e.name)
                .with("valueReference", e.value_reference.to_string())
                .with("causality", "local")
                .with("variability", "continuous")
                .with("description", &e.description)
                .with("initial", "calculated");
            if let Some(u) = &e.unit {
                el = el.with("unit", u);
            }
            out.children.push(el);
        }
        Ok(out)
    }

    fn model_structure(&self, fmi2: &Element) -> Result<Element, Error> {
        let mut out = Element::new("ModelStructure");
        for (list, tag) in [
            ("Outputs", "Output"),
            ("Derivatives", "ContinuousStateDerivative"),
            ("InitialUnknowns", "InitialUnknown"),
        ] {
            for unknown in fmi2.child(list).iter().flat_map(|l| l.children.iter()) {
                let index = unknown
                    .attr("index")
                    .ok_or_else(|| Error(format!("a {list} Unknown has no index")))?;
                let mut el =
                    Element::new(tag).with("valueReference", self.vr_of_index(index)?.to_string());
                if let Some(deps) = unknown.attr("dependencies") {
                    let vrs = deps
                        .split_whitespace()
                        .map(|i| self.vr_of_index(i).map(|vr| vr.to_string()))
                        .collect::<Result<Vec<_>, _>>()?;
                    el = el.with("dependencies", vrs.join(" "));
                }
                if let Some(kinds) = unknown.attr("dependenciesKind") {
                    el = el.with("dependenciesKind", kinds);
                }
                out.children.push(el);
            }
        }
        for e in &self.interface.event_indicators {
            let mut el = Element::new("EventIndicator")
                .with("valueReference", e.value_reference.to_string());
            if let Some(deps) = &e.dependencies {
                let list: Vec<String> = deps.iter().map(u32::to_string).collect();
                el = el.with("dependencies", list.join(" "));
            }
            if let Some(kinds) = &e.dependencies_kind {
                el = el.with("dependenciesKind", kinds.join(" "));
            }
            out.children.push(el);
        }
        Ok(out)
    }
}

/// FMI 2.0 `<SimpleType name><Real .../></SimpleType>` -> FMI 3.0 `<Float64Type name .../>`
/// (`<EnumerationType>` with its items).
fn type_definitions(fmi2: &Element) -> Result<Element, Error> {
    let mut out = Element::new("TypeDefinitions");
    for simple in &fmi2.children {
        let [ty] = simple.children.as_slice() else {
            return err("a SimpleType needs exactly one type element");
        };
        let tag = match ty.name.as_str() {
            "Real" => "Float64Type",
            "Integer" => "Int32Type",
            "Boolean" => "BooleanType",
            "String" => "StringType",
            "Enumeration" => "EnumerationType",
            other => return err(format!("SimpleType with <{other}>")),
        };
        let mut el = Element::new(tag);
        el.attributes = simple.attributes.clone();
        el.attributes.extend(ty.attributes.iter().cloned());
        el.children = ty.children.clone();
        out.children.push(el);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    const GEAR: &str = include_str!("../../../modelDescription/FourBarLandingGear.xml");
    const STROKE: &str = include_str!("../../../modelDescription/FourBarLandingGearStroke.xml");
    const RIG: &str = include_str!("../../../modelDescription/DropTestRig.xml");
    const WHEEL: &str = include_str!("../../../modelDescription/LandingWheel.xml");
    const SOURCES: [&str; 4] = [GEAR, STROKE, RIG, WHEEL];

    fn rendered(source: &str) -> Element {
        Element::parse(&render_fmi3(source).unwrap()).unwrap()
    }

    fn variable<'a>(root: &'a Element, name: &str) -> &'a Element {
        let vars = root.child("ModelVariables").unwrap();
        vars.children
            .iter()
            .find(|v| v.attr("name") == Some(name))
            .unwrap_or_else(|| panic!("no variable {name}"))
    }

    fn structure(root: &Element, tag: &str) -> Vec<(u32, Option<String>)> {
        root.child("ModelStructure")
            .unwrap()
            .children_named(tag)
            .map(|u| {
                (
                    u.attr("valueReference").unwrap().parse().unwrap(),
                    u.attr("dependencies").map(str::to_string),
                )
            })
            .collect()
    }

    fn names_of(root: &Element, tag: &str) -> Vec<String> {
        let mut out = Vec::new();
        let mut stack = vec![root];
        while let Some(e) = stack.pop() {
            if e.name == tag {
                out.push(e.name.clone());
            }
            stack.extend(e.children.iter());
        }
        out
    }

    #[test]
    fn the_root_is_fmi_3_0_with_a_derived_instantiation_token() {
        for source in SOURCES {
            let root = rendered(source);
            let md = ModelDescription::parse(source).unwrap();
            assert_eq!(root.name, "fmiModelDescription");
            assert_eq!(root.attr("fmiVersion"), Some("3.0"));
            assert_eq!(root.attr("modelName"), Some(md.model_name.as_str()));
            assert_eq!(root.attr("guid"), None);
            assert_eq!(root.attr("numberOfEventIndicators"), None);
            let token = root.attr("instantiationToken").unwrap();
            assert_eq!(token.len(), 38);
            assert_ne!(
                token,
                md.derived_guid(),
                "the FMI 2.0 GUID must not open an FMI 3.0 instance"
            );
            assert_eq!(render_fmi3(source).unwrap(), render_fmi3(source).unwrap());
            for tag in [
                "ScalarVariable",
                "Real",
                "Integer",
                "Unknown",
                "VendorAnnotations",
            ] {
                assert!(names_of(&root, tag).is_empty(), "{tag} is not FMI 3.0");
            }
        }
    }

    #[test]
    fn the_token_follows_the_fmi_3_additions() {
        let token = Fmi3Interface::parse(GEAR).unwrap().instantiation_token;
        let moved = GEAR.replace("valueReference=\"102\"", "valueReference=\"103\"");
        assert_ne!(
            token,
            Fmi3Interface::parse(&moved).unwrap().instantiation_token
        );
        let changed = GEAR.replace("start=\"0.24\"", "start=\"0.25\"");
        assert_ne!(
            token,
            Fmi3Interface::parse(&changed).unwrap().instantiation_token
        );
    }

    #[test]
    fn every_declared_variable_is_typed_with_its_attributes_and_time_comes_first() {
        for source in SOURCES {
            let root = rendered(source);
            let md = ModelDescription::parse(source).unwrap();
            let vars = &root.child("ModelVariables").unwrap().children;
            let time = &vars[0];
            assert_eq!(
                (
                    time.name.as_str(),
                    time.attr("name"),
                    time.attr("valueReference")
                ),
                ("Float64", Some("time"), Some("0"))
            );
            assert_eq!(time.attr("causality"), Some("independent"));
            assert_eq!(time.attr("start"), None);
            assert_eq!(
                vars.len(),
                1 + md.variables.len() + md.number_of_event_indicators
            );
            for (v, el) in md.variables.iter().zip(&vars[1..]) {
                let tag = match (v.var_type, &v.enumeration) {
                    (_, Some(_)) => "Enumeration",
                    (crate::VarType::Real, _) => "Float64",
                    (crate::VarType::Integer, _) => "Int32",
                    (crate::VarType::Boolean, _) => "Boolean",
                    (crate::VarType::String, _) => "String",
                };
                assert_eq!(el.name, tag, "{}", v.name);
                assert_eq!(el.attr("name"), Some(v.name.as_str()));
                assert_eq!(
                    el.attr("valueReference"),
                    Some(v.value_reference.to_string().as_str())
                );
                assert_eq!(el.attr("description"), Some(v.description.as_str()));
                assert_eq!(el.attr("causality"), Some(v.causality.as_str()));
                assert_eq!(el.attr("variability"), Some(v.variability.as_str()));
                assert_eq!(el.attr("initial"), v.initial.as_deref());
                assert_eq!(el.attr("start"), v.start.as_deref());
                assert_eq!(el.attr("unit"), v.unit.as_deref());
                assert_eq!(el.attr("displayUnit"), v.display_unit.as_deref());
                assert_eq!(el.attr("min"), v.min.as_deref());
                assert_eq!(el.attr("max"), v.max.as_deref());
                assert_eq!(el.attr("declaredType"), v.enumeration.as_deref());
            }
        }
        let gear = rendered(GEAR);
        let alpha = variable(&gear, "alpha");
        assert_eq!(
            (alpha.attr("unit"), alpha.attr("displayUnit")),
            (Some("rad"), Some("deg"))
        );
        let mass = variable(&gear, "mass");
        assert_eq!(
            (mass.attr("min"), mass.attr("start")),
            (Some("0"), Some("40"))
        );
        let law = variable(&gear, "forceLaw");
        assert_eq!(
            (law.name.as_str(), law.attr("declaredType")),
            ("Enumeration", Some("ForceLaw"))
        );
        let k_s = variable(&gear, "k_s");
        assert_eq!(
            (k_s.attr("causality"), k_s.attr("variability")),
            (Some("parameter"), Some("tunable"))
        );
    }

    #[test]
    fn nominal_and_other_type_attributes_pass_through() {
        let source = GEAR.replace(
            "<Real unit=\"N/m\" min=\"2.2250738585072014e-308\" start=\"100000\"/>",
            "<Real unit=\"N/m\" min=\"2.2250738585072014e-308\" nominal=\"1e5\" max=\"1e9\" start=\"100000\"/>",
        );
        let root = rendered(&source);
        let k_s = variable(&root, "k_s");
        assert_eq!(
            (k_s.attr("nominal"), k_s.attr("max")),
            (Some("1e5"), Some("1e9"))
        );
    }

    #[test]
    fn the_force_law_is_an_enumeration_type_and_units_are_kept() {
        let root = rendered(GEAR);
        let types = root.child("TypeDefinitions").unwrap();
        let law = types.child("EnumerationType").unwrap();
        assert_eq!(law.attr("name"), Some("ForceLaw"));
        let items: Vec<_> = law
            .children_named("Item")
            .map(|i| (i.attr("name").unwrap(), i.attr("value").unwrap()))
            .collect();
        assert_eq!(items, [("exact", "1"), ("paper", "2")]);
        let units = root.child("UnitDefinitions").unwrap();
        let rad = units
            .children
            .iter()
            .find(|u| u.attr("name") == Some("rad"))
            .unwrap();
        assert_eq!(rad.child("DisplayUnit").unwrap().attr("name"), Some("deg"));
        let cats: Vec<_> = root
            .child("LogCategories")
            .unwrap()
            .children
            .iter()
            .map(|c| c.attr("name").unwrap())
            .collect();
        assert!(cats.contains(&"logEvents") && cats.contains(&"logStatusError"));
        let exp = root.child("DefaultExperiment").unwrap();
        assert_eq!(exp.attr("stepSize"), Some("0.01"));
    }

    #[test]
    fn the_capability_flags_are_fmi_3_0_s() {
        for source in SOURCES {
            let root = rendered(source);
            let me = root.child("ModelExchange").unwrap();
            let cs = root.child("CoSimulation").unwrap();
            let model = root.attr("modelName");
            for el in [me, cs] {
                assert_eq!(el.attr("modelIdentifier"), model);
                for flag in [
                    "canGetAndSetFMUState",
                    "canSerializeFMUState",
                    "providesDirectionalDerivatives",
                    "providesAdjointDerivatives",
                ] {
                    assert_eq!(el.attr(flag), Some("true"), "{flag}");
                }
                for gone in [
                    "canGetAndSetFMUstate",
                    "providesDirectionalDerivative",
                    "canInterpolateInputs",
                    "canNotUseMemoryManagementFunctions",
                    "canRunAsynchronuously",
                    "completedIntegratorStepNotNeeded",
                ] {
                    assert_eq!(el.attr(gone), None, "{gone}");
                }
            }
            assert_eq!(me.attr("needsCompletedIntegratorStep"), Some("false"));
            assert_eq!(
                cs.attr("canHandleVariableCommunicationStepSize"),
                Some("true")
            );
            assert_eq!(cs.attr("maxOutputDerivativeOrder"), Some("1"));
            // No model has a condition that changes inside a step: see has_event_mode.
            assert_eq!(cs.attr("hasEventMode"), Some("false"));
            assert_eq!(cs.attr("providesIntermediateUpdate"), Some("false"));
            assert_eq!(me.attr("hasEventMode"), None);
        }
    }

    #[test]
    fn event_mode_is_declared_for_states_with_event_indicators() {
        let with_event = RIG.replace("numberOfEventIndicators=\"0\"", "numberOfEventIndicators=\"1\"").replace(
            "<ModelVariables>",
            "<VendorAnnotations><Tool name=\"fourbar-landing-gear\"><EventIndicator name=\"ground\" valueReference=\"50\" unit=\"m\" dependencies=\"7\" description=\"z\"/></Tool></VendorAnnotations>\n  <ModelVariables>",
        );
        let root = rendered(&with_event);
        assert_eq!(
            root.child("CoSimulation").unwrap().attr("hasEventMode"),
            Some("true")
        );
        assert_eq!(
            structure(&root, "EventIndicator"),
            [(50, Some("7".to_string()))]
        );
    }

    /// The declarations number value references like their indices; shifted
    /// value references show that FMI 3.0's references are value references.
    #[test]
    fn model_structure_and_derivatives_are_by_value_reference() {
        let mut shifted = RIG.to_string();
        for vr in (1..=25).rev() {
            shifted = shifted.replace(
                &format!("valueReference=\"{vr}\""),
                &format!("valueReference=\"{}\"", vr + 10),
            );
        }
        let root = rendered(&shifted);
        assert_eq!(variable(&root, "der(z)").attr("derivative"), Some("17"));
        assert_eq!(variable(&root, "der(v)").attr("derivative"), Some("19"));
        let s = |x: &str| Some(x.to_string());
        assert_eq!(
            structure(&root, "Output"),
            [
                (21, s("17 28")),
                (22, s("19 30")),
                (23, s("16")),
                (24, s("17 19 28 30")),
                (32, s("16 28 30")),
                (33, s("28")),
                (34, s("16")),
                (35, s("16 28 30"))
            ]
        );
        assert_eq!(
            structure(&root, "ContinuousStateDerivative"),
            [
                (18, s("19")),
                (20, s("16")),
                (29, s("30")),
                (31, s("16 28 30"))
            ]
        );
        let initial: Vec<u32> = structure(&root, "InitialUnknown")
            .iter()
            .map(|u| u.0)
            .collect();
        assert_eq!(
            initial,
            [17, 18, 19, 20, 21, 22, 23, 24, 28, 29, 30, 31, 32, 33, 34, 35]
        );
        assert_eq!(structure(&root, "InitialUnknown")[3].1, s("11 12 13 16 25"));
    }

    #[test]
    fn event_indicators_are_local_float64_variables_listed_with_dependencies() {
        let root = rendered(GEAR);
        let s = |x: &str| Some(x.to_string());
        assert_eq!(
            structure(&root, "EventIndicator"),
            [(101, s("7 8")), (102, s("7 8"))]
        );
        let margin = variable(&root, "capacityMargin");
        assert_eq!(margin.name, "Float64");
        assert_eq!(
            (
                margin.attr("causality"),
                margin.attr("variability"),
                margin.attr("initial")
            ),
            (Some("local"), Some("continuous"), Some("calculated"))
        );
        assert_eq!(structure(&rendered(STROKE), "EventIndicator").len(), 4);
        assert!(structure(&rendered(RIG), "EventIndicator").is_empty());
        // Outputs and initial unknowns are the FMI 2.0 ones, by value reference.
        let md = ModelDescription::parse(GEAR).unwrap();
        let vr = |i: &usize| md.variables[i - 1].value_reference;
        let outputs: Vec<u32> = structure(&root, "Output").iter().map(|u| u.0).collect();
        assert_eq!(outputs, md.outputs.iter().map(vr).collect::<Vec<_>>());
        let initial: Vec<u32> = structure(&root, "InitialUnknown")
            .iter()
            .map(|u| u.0)
            .collect();
        assert_eq!(
            initial,
            md.initial_unknowns.iter().map(vr).collect::<Vec<_>>()
        );
        // An output without dependencies depends on every known, in both versions.
        let all = GEAR.replacen(
            "<Unknown index=\"20\" dependencies=\"7 8\" dependenciesKind=\"dependent dependent\"/>",
            "<Unknown index=\"20\"/>",
            1,
        );
        assert_eq!(structure(&rendered(&all), "Output")[10], (20, None));
    }

    #[test]
    fn declaration_errors_are_explained() {
        let e = |source: String| render_fmi3(&source).unwrap_err().0;
        let at_zero = GEAR.replace("valueReference=\"5\"", "valueReference=\"0\"");
        assert!(e(at_zero).contains("clashes with time"));
        let clash = GEAR.replace("valueReference=\"101\"", "valueReference=\"9\"");
        assert!(e(clash).contains("capacityMargin (value reference 9) clashes with verticalLoad"));
        let count = GEAR.replace(
            "numberOfEventIndicators=\"2\"",
            "numberOfEventIndicators=\"3\"",
        );
        assert!(e(count).contains("numberOfEventIndicators is 3"));
        let flag = GEAR.replace(
            "canInterpolateInputs=",
            "canDoMagic=\"true\" canInterpolateInputs=",
        );
        assert!(e(flag).contains("CoSimulation/@canDoMagic"));
        let unit = GEAR.replace(
            "valueReference=\"101\" unit=\"N\"",
            "valueReference=\"101\" unit=\"lbf\"",
        );
        assert!(e(unit).contains("unit lbf"));
        let dep = GEAR.replacen(
            "dependencies=\"7 8\" dependenciesKind=\"dependent dependent\" description=\"Event",
            "dependencies=\"7 99\" dependenciesKind=\"dependent dependent\" description=\"Event",
            1,
        );
        assert!(e(dep).contains("value reference 99"));
    }

    #[test]
    fn the_fmi_2_0_render_does_not_change_with_the_fmi_3_0_additions() {
        for source in [GEAR, STROKE] {
            let start = source.find("\n  <VendorAnnotations>").unwrap();
            let end =
                source.find("</VendorAnnotations>\n").unwrap() + "</VendorAnnotations>\n".len();
            let without = format!("{}{}", &source[..start], &source[end..]);
            assert_eq!(
                crate::render(source).unwrap(),
                crate::render(&without).unwrap()
            );
        }
        // Another tool's annotation stays in the FMI 2.0 package and becomes an
        // FMI 3.0 Annotation.
        let other = GEAR.replace(
            "<VendorAnnotations>",
            "<VendorAnnotations>\n    <Tool name=\"other\"><Note x=\"1\"/></Tool>",
        );
        let fmi2 = crate::render(&other).unwrap();
        assert!(fmi2.contains("<Tool name=\"other\">"));
        assert!(!fmi2.contains("<EventIndicator"));
        let root = rendered(&other);
        let note = root
            .child("Annotations")
            .unwrap()
            .child("Annotation")
            .unwrap();
        assert_eq!(note.attr("type"), Some("other"));
        assert_eq!(note.child("Note").unwrap().attr("x"), Some("1"));
    }
}
