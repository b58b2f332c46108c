//! Generates the variable table from the modelDescription source, so the
//! code compiles against exactly the interface the packaged XML declares.

fn main() {
    landing_gear_md::build_variable_table(
        "../../modelDescription/LandingWheel.xml",
        "variables.rs",
    );
}
