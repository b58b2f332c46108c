//! The importer's reading of a packaged modelDescription.xml, FMI 2.0 or FMI
//! 3.0, into the one tree ([`ModelDescription`]): what a host needs to load,
//! instantiate and connect an FMU. No source checks here (those are
//! [`ModelDescription::check`]'s, for our own sources): an importer reads what
//! it is given and refuses only what it cannot use.
use crate::tree::Element;
use crate::{Dependencies, Enumeration, Error, ModelDescription, VarType, Variable};

impl ModelDescription {
    /// Reads an FMI 2.0 or FMI 3.0 modelDescription.xml (by its `fmiVersion`).
    /// In FMI 3.0's reading, `guid` holds the instantiationToken, indices are
    /// 1-based into `variables` as in FMI 2.0 (FMI 3.0 names value
    /// references), Float32/Float64 are [`VarType::Real`] and the integer types
    /// [`VarType::Integer`].
    pub fn read(xml: &str) -> Result<ModelDescription, Error> {
        let root = Element::parse(xml)?;
        if root.name != "fmiModelDescription" {
            return Err(Error(format!(
                "the root element is <{}>, not <fmiModelDescription>",
                root.name
            )));
        }
        match root.attr("fmiVersion") {
            Some("2.0") => ModelDescription::parse_fmi2(xml),
            Some("3.0") => read_fmi3(&root),
            other => Err(Error(format!(
                "fmiVersion is {:?}: neither FMI 2.0 nor FMI 3.0",
                other.unwrap_or("missing")
            ))),
        }
    }

    /// The position of the variable `name` in `variables` (0-based).
    pub fn index(&self, name: &str) -> Option<usize> {
        self.variables.iter().position(|v| v.name == name)
    }

    /// Whether the output `output` depends directly on any of `inputs` (all
    /// 0-based positions in `variables`): by ModelStructure's Outputs; an
    /// output listed without dependencies, or not listed, depends on all.
    pub fn feeds_through(&self, output: usize, inputs: &[usize]) -> bool {
        match self
            .dependencies
            .iter()
            .find(|d| !d.initial && d.index == output + 1)
        {
            Some(Dependencies { on: Some(on), .. }) => {
                on.iter().any(|(known, _)| inputs.contains(&(known - 1)))
            }
            _ => true,
        }
    }

    /// The number of continuous states (one derivative each).
    pub fn number_of_continuous_states(&self) -> usize {
        self.derivatives.len()
    }
}

impl Variable {
    /// The type as FMI 2.0 names its element: Real, Integer, Boolean, String,
    /// or Enumeration (read and written as an Integer).
    pub fn type_name(&self) -> &'static str {
        if self.enumeration.is_some() {
            "Enumeration"
        } else {
            self.var_type.name()
        }
    }

    /// The declared start as a number (a Boolean's true is 1), if any.
    pub fn start_value(&self) -> Result<Option<f64>, Error> {
        number(&self.name, "start", self.start.as_deref())
    }

    pub fn min_value(&self) -> Result<Option<f64>, Error> {
        number(&self.name, "min", self.min.as_deref())
    }

    pub fn max_value(&self) -> Result<Option<f64>, Error> {
        number(&self.name, "max", self.max.as_deref())
    }
}

fn number(variable: &str, attribute: &str, text: Option<&str>) -> Result<Option<f64>, Error> {
    match text.map(str::trim) {
        None => Ok(None),
        Some("true") => Ok(Some(1.0)),
        Some("false") => Ok(Some(0.0)),
        Some(s) => s.parse::<f64>().map(Some).map_err(|_| {
            Error(format!(
                "variable {variable}: {attribute} = {s:?} is not a number"
            ))
        }),
    }
}

fn read_fmi3(root: &Element) -> Result<ModelDescription, Error> {
    let text = |e: &Element, k: &str| e.attr(k).map(str::to_string);
    let attrs = |e: &Element| e.attributes.iter().cloned().collect();
    let mut md = ModelDescription {
        fmi_version: "3.0".into(),
        model_name: text(root, "modelName").unwrap_or_default(),
        guid: text(root, "instantiationToken").unwrap_or_default(),
        ..ModelDescription::default()
    };
    let me = root.child("ModelExchange");
    let cs = root.child("CoSimulation");
    md.model_exchange = me.map(attrs);
    if let Some(cs) = cs {
        md.co_simulation = attrs(cs);
    }
    md.model_identifier = cs
        .or(me)
        .and_then(|e| text(e, "modelIdentifier"))
        .unwrap_or_default();
    if let Some(e) = root.child("DefaultExperiment") {
        md.default_experiment = attrs(e);
    }
    for c in root
        .child("LogCategories")
        .iter()
        .flat_map(|l| l.children_named("Category"))
    {
        md.log_categories.push((
            text(c, "name").unwrap_or_default(),
            text(c, "description").unwrap_or_default(),
        ));
    }
    for u in root
        .child("UnitDefinitions")
        .iter()
        .flat_map(|l| l.children_named("Unit"))
    {
        md.units.push(text(u, "name").unwrap_or_default());
        for d in u.children_named("DisplayUnit") {
            md.display_units.push(text(d, "name").unwrap_or_default());
        }
    }
    for t in root
        .child("TypeDefinitions")
        .iter()
        .flat_map(|l| l.children_named("EnumerationType"))
    {
        let mut items = Vec::new();
        for item in t.children_named("Item") {
            let name = text(item, "name").unwrap_or_default();
            let value = item
                .attr("value")
                .and_then(|v| v.parse().ok())
                .ok_or_else(|| {
                    Error(format!(
                        "enumeration item {name}: value missing or not an integer"
                    ))
                })?;
            items.push((name, value));
        }
        md.enumerations.push(Enumeration {
            name: text(t, "name").unwrap_or_default(),
            items,
        });
    }
    let mut derivative_of = Vec::new();
    for v in root
        .child("ModelVariables")
        .iter()
        .flat_map(|l| &l.children)
    {
        let name = text(v, "name").ok_or_else(|| Error(format!("a <{}> has no name", v.name)))?;
        let value_reference = v
            .attr("valueReference")
            .and_then(|r| r.parse().ok())
            .ok_or_else(|| {
                Error(format!(
                    "variable {name}: valueReference missing or not an unsigned integer"
                ))
            })?;
        let (var_type, continuous) = match v.name.as_str() {
            "Float32" | "Float64" => (VarType::Real, true),
            "Int8" | "UInt8" | "Int16" | "UInt16" | "Int32" | "UInt32" | "Int64" | "UInt64"
            | "Enumeration" => (VarType::Integer, false),
            "Boolean" => (VarType::Boolean, false),
            "String" => (VarType::String, false),
            other => {
                return Err(Error(format!(
                    "variable {name}: unsupported type element <{other}>"
                )))
            }
        };
        derivative_of.push(v.attr("derivative").map(str::to_string));
        md.variables.push(Variable {
            value_reference,
            description: text(v, "description").unwrap_or_default(),
            causality: text(v, "causality").unwrap_or_else(|| "local".into()),
            variability: text(v, "variability")
                .unwrap_or_else(|| if continuous { "continuous" } else { "discrete" }.into()),
            initial: text(v, "initial"),
            var_type,
            start: text(v, "start"),
            unit: text(v, "unit"),
            display_unit: text(v, "displayUnit"),
            min: text(v, "min"),
            max: text(v, "max"),
            nominal: text(v, "nominal"),
            enumeration: (v.name == "Enumeration")
                .then(|| text(v, "declaredType"))
                .flatten(),
            derivative: None,
            name,
        });
    }
    // FMI 3.0 refers to variables by value reference; the tree by 1-based index.
    let index_of = |vr: &str, what: &str| -> Result<usize, Error> {
        vr.parse::<u32>()
            .ok()
            .and_then(|vr| md.variables.iter().position(|v| v.value_reference == vr))
            .map(|i| i + 1)
            .ok_or_else(|| Error(format!("{what}: no variable has value reference {vr:?}")))
    };
    let mut derivatives = Vec::new();
    for (i, of) in derivative_of.iter().enumerate() {
        if let Some(of) = of {
            let what = format!("the derivative of {}", md.variables[i].name);
            derivatives.push((i, index_of(of, &what)?));
        }
    }
    let mut unknowns = Vec::new();
    for u in root
        .child("ModelStructure")
        .iter()
        .flat_map(|l| &l.children)
    {
        let what = format!("a ModelStructure <{}>", u.name);
        let index = index_of(u.attr("valueReference").unwrap_or(""), &what)?;
        let on = match u.attr("dependencies") {
            None => None,
            Some(list) => {
                let known: Vec<usize> = list
                    .split_whitespace()
                    .map(|vr| index_of(vr, &what))
                    .collect::<Result<_, _>>()?;
                let kinds: Vec<String> = match u.attr("dependenciesKind") {
                    Some(k) => k.split_whitespace().map(String::from).collect(),
                    None => vec!["dependent".into(); known.len()],
                };
                if kinds.len() != known.len() {
                    return Err(Error(format!(
                        "{what}: {} dependencies but {} kinds",
                        known.len(),
                        kinds.len()
                    )));
                }
                Some(known.into_iter().zip(kinds).collect())
            }
        };
        unknowns.push((u.name.as_str(), index, on));
    }
    for (i, state) in derivatives {
        md.variables[i].derivative = Some(state);
    }
    for (kind, index, on) in unknowns {
        match kind {
            "Output" => md.outputs.push(index),
            "ContinuousStateDerivative" => md.derivatives.push(index),
            "InitialUnknown" => md.initial_unknowns.push(index),
            "EventIndicator" => md.number_of_event_indicators += 1,
            _ => continue,
        }
        if kind != "EventIndicator" {
            md.dependencies.push(Dependencies {
                index,
                initial: kind == "InitialUnknown",
                on,
            });
        }
    }
    Ok(md)
}

#[cfg(test)]
mod tests {
    use crate::{render, render_fmi3, Fmi3Interface, ModelDescription, VarType};

    fn sources() -> Vec<String> {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../modelDescription");
        [
            "FourBarLandingGear",
            "FourBarLandingGearStroke",
            "DropTestRig",
            "LandingWheel",
        ]
        .iter()
        .map(|m| std::fs::read_to_string(dir.join(format!("{m}.xml"))).unwrap())
        .collect()
    }

    #[test]
    fn reads_the_rendered_fmi2_xml_as_the_source_declares_it() {
        for source in sources() {
            let declared = ModelDescription::parse(&source).unwrap();
            let read = ModelDescription::read(&render(&source).unwrap()).unwrap();
            assert_eq!(read.variables, declared.variables);
            assert_eq!(read.dependencies, declared.dependencies);
            assert_eq!(read.model_identifier, declared.model_identifier);
            assert!(!read.guid.is_empty() && read.guid != crate::GUID_PLACEHOLDER);
        }
    }

    /// The FMI 3.0 document, generated from the FMI 2.0 source, reads back into
    /// the source's variables (plus `time` and the event indicators) and
    /// structure (value references mapped back to the source's indices).
    #[test]
    fn reads_the_rendered_fmi3_xml_into_the_same_tree() {
        for source in sources() {
            let declared = Fmi3Interface::parse(&source).unwrap();
            let md2 = &declared.md;
            let md3 = ModelDescription::read(&render_fmi3(&source).unwrap()).unwrap();
            let id = &md2.model_identifier;
            assert_eq!(md3.fmi_version, "3.0");
            assert_eq!(&md3.model_identifier, id);
            assert_eq!(md3.guid, declared.instantiation_token, "{id}");
            assert!(md3.model_exchange.is_some(), "{id}");
            assert_eq!(
                md3.number_of_event_indicators,
                declared.event_indicators.len()
            );
            assert_eq!(
                md3.variables.len(),
                md2.variables.len() + 1 + declared.event_indicators.len(),
                "{id}: the variables, time and the event indicators"
            );
            let same = |i2: usize| md3.index(&md2.variables[i2 - 1].name).unwrap() + 1;
            for v in &md2.variables {
                let r = md3.variable(&v.name).unwrap();
                assert_eq!(
                    (
                        r.value_reference,
                        &r.causality,
                        &r.variability,
                        &r.start,
                        &r.unit
                    ),
                    (
                        v.value_reference,
                        &v.causality,
                        &v.variability,
                        &v.start,
                        &v.unit
                    ),
                    "{id}.{}",
                    v.name
                );
                let ty = if v.enumeration.is_some() {
                    VarType::Integer
                } else {
                    v.var_type
                };
                assert_eq!(
                    (r.var_type, &r.enumeration),
                    (ty, &v.enumeration),
                    "{id}.{}",
                    v.name
                );
                assert_eq!(r.derivative, v.derivative.map(same), "{id}.{}", v.name);
            }
            let outputs: Vec<usize> = md2.outputs.iter().map(|&i| same(i)).collect();
            assert_eq!(md3.outputs, outputs, "{id}");
            let derivatives: Vec<usize> = md2.derivatives.iter().map(|&i| same(i)).collect();
            assert_eq!(md3.derivatives, derivatives, "{id}");
            for &o in &md2.outputs {
                for (k, input) in md2.variables.iter().enumerate() {
                    if input.causality == "input" {
                        assert_eq!(
                            md3.feeds_through(same(o) - 1, &[same(k + 1) - 1]),
                            md2.feeds_through(o - 1, &[k]),
                            "{id}: output {o} on {}",
                            input.name
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn numbers_and_feedthrough() {
        let xml = r#"<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{g}">
  <CoSimulation modelIdentifier="m"/>
  <ModelVariables>
    <ScalarVariable name="p" valueReference="1" causality="parameter" variability="fixed"><Real start="2" min="0" unit="kg"/></ScalarVariable>
    <ScalarVariable name="u" valueReference="2" causality="input"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="3" causality="output"><Real/></ScalarVariable>
    <ScalarVariable name="z" valueReference="4" causality="output"><Boolean/></ScalarVariable>
    <ScalarVariable name="s" valueReference="5" causality="local"><Boolean start="true"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="3" dependencies="2"/><Unknown index="4" dependencies="5"/></Outputs></ModelStructure>
</fmiModelDescription>"#;
        let md = ModelDescription::read(xml).unwrap();
        let p = md.variable("p").unwrap();
        assert_eq!(
            (p.start_value(), p.min_value(), p.max_value()),
            (Ok(Some(2.0)), Ok(Some(0.0)), Ok(None))
        );
        assert_eq!(md.variable("s").unwrap().start_value(), Ok(Some(1.0)));
        assert_eq!(md.index("y"), Some(2));
        assert!(md.feeds_through(2, &[1]));
        assert!(!md.feeds_through(3, &[1]));
        assert!(md.feeds_through(0, &[1]), "unlisted: assume feedthrough");
        let bad = xml.replace("start=\"2\"", "start=\"two\"");
        let bad = ModelDescription::read(&bad).unwrap();
        assert!(bad.variable("p").unwrap().start_value().is_err());
        assert!(ModelDescription::read(&xml.replace("\"2.0\"", "\"1.0\"")).is_err());
    }
}
