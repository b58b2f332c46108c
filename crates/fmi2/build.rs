//! Generates the variable table of the layer's test model (`tests/mock/Mock.xml`),
//! through the same generator as every model crate's.

fn main() {
    landing_gear_md::build_variable_table("tests/mock/Mock.xml", "mock_variables.rs");
}
