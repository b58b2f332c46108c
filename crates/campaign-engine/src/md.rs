//! What the master needs from an FMU's modelDescription.xml: the GUID, the
//! Co-Simulation model identifier, the scalar variables (with their units) and
//! which inputs each output depends on directly (ModelStructure).

use crate::xml::{self, Element};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    Enumeration,
    String,
}

impl VarType {
    pub fn name(self) -> &'static str {
        match self {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
            VarType::Enumeration => "Enumeration",
            VarType::String => "String",
        }
    }
}

#[derive(Clone, Debug)]
pub struct Variable {
    pub name: String,
    pub value_reference: u32,
    pub var_type: VarType,
    pub causality: String,
    pub variability: String,
    /// The declared start, min and max (numeric types), if any.
    pub start: Option<f64>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    /// The unit: the type element's, else its declaredType's (Real only).
    pub unit: Option<String>,
}

#[derive(Clone, Debug)]
pub struct ModelDescription {
    pub guid: String,
    pub model_name: String,
    pub model_identifier: String,
    pub variables: Vec<Variable>,
    /// For each output (index into `variables`), the indices of the variables
    /// it depends on; None where the file does not say (any dependency).
    pub output_dependencies: Vec<(usize, Option<Vec<usize>>)>,
}

impl ModelDescription {
    pub fn variable(&self, name: &str) -> Option<&Variable> {
        self.variables.iter().find(|v| v.name == name)
    }

    pub fn index(&self, name: &str) -> Option<usize> {
        self.variables.iter().position(|v| v.name == name)
    }

    /// Whether output `output` (an index) depends directly on any of `inputs`.
    pub fn feeds_through(&self, output: usize, inputs: &[usize]) -> bool {
        match self.output_dependencies.iter().find(|(o, _)| *o == output) {
            Some((_, Some(deps))) => deps.iter().any(|d| inputs.contains(d)),
            // An output the ModelStructure lists without dependencies, or does
            // not list: assume it depends on everything.
            _ => true,
        }
    }
}

fn number(e: &Element, name: &str) -> Result<Option<f64>, String> {
    match e.attr(name) {
        None => Ok(None),
        Some("true") => Ok(Some(1.0)),
        Some("false") => Ok(Some(0.0)),
        Some(s) => s
            .trim()
            .parse::<f64>()
            .map(Some)
            .map_err(|_| format!("{name}=\"{s}\" is not a number")),
    }
}

pub fn parse(text: &str) -> Result<ModelDescription, String> {
    let root = xml::parse(text)?;
    if root.name != "fmiModelDescription" {
        return Err(format!(
            "root element is {}, not fmiModelDescription",
            root.name
        ));
    }
    if root.attr("fmiVersion") != Some("2.0") {
        return Err(format!(
            "fmiVersion is {:?}, not 2.0",
            root.attr("fmiVersion").unwrap_or("missing")
        ));
    }
    let guid = root.attr("guid").ok_or("no guid")?.to_string();
    let model_identifier = root
        .child("CoSimulation")
        .and_then(|c| c.attr("modelIdentifier"))
        .ok_or("the FMU does not implement Co-Simulation")?
        .to_string();
    // The units of the declared Real types, for variables that name one.
    let mut type_units = Vec::new();
    if let Some(types) = root.child("TypeDefinitions") {
        for t in types.children_named("SimpleType") {
            if let (Some(name), Some(unit)) =
                (t.attr("name"), t.child("Real").and_then(|r| r.attr("unit")))
            {
                type_units.push((name.to_string(), unit.to_string()));
            }
        }
    }
    let mut variables = Vec::new();
    if let Some(list) = root.child("ModelVariables") {
        for sv in list.children_named("ScalarVariable") {
            let name = sv.attr("name").ok_or("a ScalarVariable without name")?;
            let value_reference = sv
                .attr("valueReference")
                .and_then(|s| s.parse().ok())
                .ok_or_else(|| format!("{name}: bad valueReference"))?;
            let ty = sv
                .children
                .iter()
                .find(|c| {
                    matches!(
                        c.name.as_str(),
                        "Real" | "Integer" | "Boolean" | "Enumeration" | "String"
                    )
                })
                .ok_or_else(|| format!("{name}: no type element"))?;
            let var_type = match ty.name.as_str() {
                "Real" => VarType::Real,
                "Integer" => VarType::Integer,
                "Boolean" => VarType::Boolean,
                "Enumeration" => VarType::Enumeration,
                _ => VarType::String,
            };
            let numeric = var_type != VarType::String;
            let (start, min, max) = if numeric {
                let e = |n| number(ty, n).map_err(|m| format!("{name}: {m}"));
                (e("start")?, e("min")?, e("max")?)
            } else {
                (None, None, None)
            };
            let unit = (var_type == VarType::Real)
                .then(|| {
                    ty.attr("unit").map(str::to_string).or_else(|| {
                        let declared = ty.attr("declaredType")?;
                        type_units
                            .iter()
                            .find(|(n, _)| n == declared)
                            .map(|(_, u)| u.clone())
                    })
                })
                .flatten();
            variables.push(Variable {
                name: name.to_string(),
                value_reference,
                var_type,
                causality: sv.attr("causality").unwrap_or("local").to_string(),
                variability: sv.attr("variability").unwrap_or("continuous").to_string(),
                start,
                min,
                max,
                unit,
            });
        }
    }
    let mut output_dependencies = Vec::new();
    if let Some(outputs) = root
        .child("ModelStructure")
        .and_then(|m| m.child("Outputs"))
    {
        for u in outputs.children_named("Unknown") {
            let index: usize = u
                .attr("index")
                .and_then(|s| s.parse().ok())
                .filter(|&i: &usize| i >= 1 && i <= variables.len())
                .ok_or("ModelStructure: bad Unknown index")?;
            let deps = match u.attr("dependencies") {
                None => None,
                Some(s) => Some(
                    s.split_whitespace()
                        .map(|d| {
                            d.parse::<usize>()
                                .ok()
                                .filter(|&i| i >= 1 && i <= variables.len())
                                .map(|i| i - 1)
                                .ok_or("ModelStructure: bad dependency index")
                        })
                        .collect::<Result<Vec<_>, _>>()?,
                ),
            };
            output_dependencies.push((index - 1, deps));
        }
    }
    Ok(ModelDescription {
        guid,
        model_name: root.attr("modelName").unwrap_or("").to_string(),
        model_identifier,
        variables,
        output_dependencies,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const MD: &str = r#"<?xml version="1.0"?>
<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{g}">
  <CoSimulation modelIdentifier="m"/>
  <TypeDefinitions><SimpleType name="Force"><Real unit="N"/></SimpleType></TypeDefinitions>
  <ModelVariables>
    <ScalarVariable name="p" valueReference="1" causality="parameter" variability="fixed"><Real start="2" min="0" unit="kg"/></ScalarVariable>
    <ScalarVariable name="u" valueReference="2" causality="input"><Real start="0" declaredType="Force"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="3" causality="output"><Real/></ScalarVariable>
    <ScalarVariable name="z" valueReference="4" causality="output"><Boolean/></ScalarVariable>
    <ScalarVariable name="s" valueReference="5" causality="local"><Real/></ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="3" dependencies="2"/><Unknown index="4" dependencies="5"/></Outputs></ModelStructure>
</fmiModelDescription>"#;

    #[test]
    fn reads_variables_and_feedthrough() {
        let md = parse(MD).unwrap();
        assert_eq!(md.guid, "{g}");
        assert_eq!(md.model_identifier, "m");
        let p = md.variable("p").unwrap();
        assert_eq!((p.start, p.min, p.max), (Some(2.0), Some(0.0), None));
        assert_eq!(p.unit.as_deref(), Some("kg"));
        assert_eq!(md.variable("u").unwrap().unit.as_deref(), Some("N"));
        assert_eq!(md.variable("y").unwrap().unit, None);
        assert_eq!(md.variable("z").unwrap().var_type, VarType::Boolean);
        assert!(md.feeds_through(2, &[1]));
        assert!(!md.feeds_through(3, &[1]));
        assert!(md.feeds_through(0, &[1]), "unlisted: assume feedthrough");
    }

    #[test]
    fn refuses_model_exchange_only() {
        let me = MD.replace("CoSimulation", "ModelExchange");
        assert!(parse(&me).unwrap_err().contains("Co-Simulation"));
    }
}
