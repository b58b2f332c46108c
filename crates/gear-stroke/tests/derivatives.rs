//! Directional derivatives, input interpolation and output derivatives through the C API,
//! checked against central differences of the FMU itself (independent instances, evaluated at
//! perturbed inputs and parameters).
mod common;

use common::{vr, Fmu, Shape};
use gear_stroke::export::*;
use gear_stroke::types::*;
use gear_stroke::vars::Var;
use landing_gear_model::{DamperLaw, ForceLaw};

/// Every Real unknown of the variable table (the outputs and the calculated parameters), so a
/// new output is checked here without being listed.
fn unknowns() -> Vec<Var> {
    fmi_testing::real_unknowns()
}

#[test]
fn the_checked_unknowns_are_the_real_outputs_and_the_calculated_parameters() {
    let u = unknowns();
    assert_eq!(u.len(), 22, "{u:?}");
    for v in [
        Var::Force,
        Var::Damping,
        Var::DamperForce,
        Var::Capacity,
        Var::Travel,
    ] {
        assert!(u.contains(&v), "{v:?} missing from {u:?}");
    }
    assert!(!u.contains(&Var::Contact) && !u.contains(&Var::Stroke));
}

/// One point of the checks: a gear and its inputs.
#[derive(Clone, Copy, Debug)]
struct Point {
    shape: Shape,
    k_s: f64,
    stroke: f64,
    rate: f64,
}

impl Point {
    fn fmu(&self) -> Fmu {
        let f = Fmu::new();
        self.shape.set_on(&f);
        assert_eq!(f.set(Var::KS, self.k_s), fmi2OK);
        assert_eq!(f.set(Var::Stroke, self.stroke), fmi2OK);
        assert_eq!(f.set(Var::StrokeRate, self.rate), fmi2OK);
        assert_eq!(f.init(), fmi2OK, "{:?}", f.take_log());
        f
    }

    fn outputs(&self) -> Vec<f64> {
        let f = self.fmu();
        unknowns().into_iter().map(|v| f.get(v)).collect()
    }

    /// The point moved by `d` along `known`.
    fn moved(&self, known: Var, d: f64) -> Point {
        let mut p = *self;
        match known {
            Var::Stroke => p.stroke += d,
            Var::StrokeRate => p.rate += d,
            Var::KS => p.k_s += d,
            Var::CD => p.shape.c_d += d,
            Var::CQ => p.shape.c_q += d,
            Var::ReboundFactor => p.shape.rebound_factor += d,
            _ => unreachable!(),
        }
        p
    }
}

fn directional(f: &Fmu, unknowns: &[Var], knowns: &[Var], seeds: &[f64]) -> (fmi2Status, Vec<f64>) {
    let u: Vec<u32> = unknowns.iter().map(|&v| vr(v)).collect();
    let k: Vec<u32> = knowns.iter().map(|&v| vr(v)).collect();
    let mut out = vec![f64::NAN; u.len()];
    let s = unsafe {
        fmi2GetDirectionalDerivative(
            f.c,
            u.as_ptr(),
            u.len(),
            k.as_ptr(),
            k.len(),
            seeds.as_ptr(),
            out.as_mut_ptr(),
        )
    };
    (s, out)
}

fn points() -> Vec<(&'static str, Point)> {
    // c_q > 0 so that its central difference stays valid; the linear law does not use it.
    let nominal = Shape {
        c_d: 2000.0,
        c_q: 500.0,
        ..Shape::NOMINAL
    };
    let wide = Shape {
        a: 0.2,
        b: 0.4,
        l0: 0.35,
        law: ForceLaw::Exact,
        c_d: 800.0,
        ..nominal
    };
    // The orifice damper, 3 times stiffer on rebound (c_d is then not used).
    let orifice = Shape {
        damper_law: DamperLaw::Orifice,
        c_q: 2500.0,
        rebound_factor: 3.0,
        ..nominal
    };
    let at = |shape: Shape, stroke: f64, rate: f64| Point {
        shape,
        k_s: 1e5,
        stroke,
        rate,
    };
    vec![
        ("compressing", at(nominal, 0.05, 0.3)),
        ("past the peak, rebounding", at(nominal, 0.3, -0.2)),
        (
            "eq. 8",
            at(
                Shape {
                    law: ForceLaw::Paper,
                    ..nominal
                },
                0.1,
                0.5,
            ),
        ),
        ("b != 1.5a", at(wide, 0.12, 0.4)),
        (
            "b != 1.5a, eq. 8",
            at(
                Shape {
                    law: ForceLaw::Paper,
                    ..wide
                },
                0.2,
                -0.3,
            ),
        ),
        ("orifice, compressing", at(orifice, 0.05, 0.8)),
        ("orifice, rebounding past the peak", at(orifice, 0.3, -0.3)),
        (
            "orifice, eq. 8, b != 1.5a",
            at(
                Shape {
                    law: ForceLaw::Paper,
                    damper_law: DamperLaw::Orifice,
                    c_q: 1200.0,
                    rebound_factor: 2.0,
                    ..wide
                },
                0.15,
                -0.4,
            ),
        ),
        (
            "linear, stiffer on rebound",
            at(
                Shape {
                    rebound_factor: 2.5,
                    ..nominal
                },
                0.1,
                -0.6,
            ),
        ),
        ("on the stop", at(nominal, 0.6, 0.3)),
        ("off the ground", at(nominal, -0.01, -0.5)),
        (
            "lifted off by the damper",
            at(
                Shape {
                    c_d: 5000.0,
                    ..nominal
                },
                0.05,
                -5.0,
            ),
        ),
    ]
}

#[test]
fn directional_derivatives_match_central_differences_for_every_output() {
    for (name, point) in points() {
        let f = point.fmu();
        // Steps well inside each regime and large enough for the rounding of the outputs.
        for (known, step) in [
            (Var::Stroke, 1e-6),
            (Var::StrokeRate, 1e-5),
            (Var::KS, 1.0),
            (Var::CD, 0.1),
            (Var::CQ, 0.1),
            (Var::ReboundFactor, 1e-6),
        ] {
            let (s, got) = directional(&f, &unknowns(), &[known], &[1.0]);
            assert_eq!(s, fmi2OK, "{name}: {:?}", f.take_log());
            let plus = point.moved(known, step).outputs();
            let minus = point.moved(known, -step).outputs();
            for (i, var) in unknowns().iter().enumerate() {
                let fd = (plus[i] - minus[i]) / (2.0 * step);
                let scale = fd.abs().max(got[i].abs());
                assert!(
                    (fd - got[i]).abs() <= 1e-6 * scale + 1e-9,
                    "{name}: d {var:?} / d {known:?} = {} vs central difference {fd}",
                    got[i]
                );
            }
        }
    }
}

#[test]
fn seeds_combine_linearly_and_other_knowns_are_refused() {
    let named = |name: &str| points().into_iter().find(|p| p.0 == name).unwrap().1;
    let knowns = [
        Var::Stroke,
        Var::StrokeRate,
        Var::KS,
        Var::CD,
        Var::CQ,
        Var::ReboundFactor,
    ];
    let seeds = [0.5, -2.0, 3.0, 7.0, -1.5, 4.0];
    for point in [
        named("compressing"),
        named("orifice, rebounding past the peak"),
    ] {
        let f = point.fmu();
        let (s, combined) = directional(&f, &unknowns(), &knowns, &seeds);
        assert_eq!(s, fmi2OK);
        for (i, var) in unknowns().iter().enumerate() {
            let mut sum = 0.0;
            for (known, seed) in knowns.iter().zip(seeds) {
                sum += seed * directional(&f, &[*var], &[*known], &[1.0]).1[0];
            }
            assert!(
                (combined[i] - sum).abs() <= 1e-12 * sum.abs().max(1.0),
                "{var:?}"
            );
        }
    }
    let point = named("compressing");
    for (unknown, known, words) in [
        (Var::Force, Var::A, "a cannot be a known"),
        (
            Var::Force,
            Var::KStop,
            "k_stop cannot be a known: derivatives are with respect to stroke, strokeRate, k_s, c_d, c_q and reboundFactor",
        ),
        (Var::Stroke, Var::Stroke, "stroke is not an output"),
        (Var::KS, Var::Stroke, "k_s is not an output"),
    ] {
        let f = point.fmu();
        let (s, _) = directional(&f, &[unknown], &[known], &[1.0]);
        assert_eq!(s, fmi2Error, "{words}");
        assert!(f.last().raw.contains(words), "{words}");
    }
}

#[test]
fn an_unbounded_derivative_is_an_error_that_says_where() {
    // Exact law, b != 1.5a, at the end of travel: h is at its minimum, so alpha moves infinitely
    // fast with the stroke; the forces' derivatives stay finite.
    let shape = Shape {
        a: 0.2,
        b: 0.4,
        l0: 0.35,
        ..Shape::NOMINAL
    };
    let f = shape.cs();
    let travel = f.get(Var::Travel);
    assert_eq!(f.set(Var::Stroke, travel), fmi2OK);
    assert_eq!(f.step(0.0, 0.1), fmi2OK);
    let (s, d) = directional(
        &f,
        &[Var::Force, Var::Stiffness, Var::SpringLength],
        &[Var::Stroke],
        &[1.0],
    );
    assert_eq!(s, fmi2OK);
    assert!(d.iter().all(|x| x.is_finite()));
    // With respect to k_s, alpha does not move at all.
    let (s, d) = directional(&f, &[Var::Alpha], &[Var::KS, Var::Stroke], &[1.0, 0.0]);
    assert_eq!((s, d[0]), (fmi2OK, 0.0));
    for angle in [Var::Alpha, Var::Beta, Var::Theta3, Var::Theta4] {
        let f = shape.cs();
        assert_eq!(f.set(Var::Stroke, travel), fmi2OK);
        let (s, _) = directional(&f, &[angle], &[Var::Stroke], &[1.0]);
        assert_eq!(s, fmi2Error);
        let m = f.last();
        let name = gear_stroke::vars::Variable::name(angle);
        assert!(
            m.raw.starts_with(&format!(
                "fmi2GetDirectionalDerivative: d {name} / d stroke is unbounded at stroke = {travel} m"
            )),
            "{}",
            m.raw
        );
        assert!(m.raw.contains("end of travel"), "{}", m.raw);
    }
    // b = 1.5a: finite at the end of travel too.
    let f = Shape::NOMINAL.cs();
    assert_eq!(f.set(Var::Stroke, f.get(Var::Travel)), fmi2OK);
    let (s, d) = directional(&f, &[Var::Alpha, Var::Theta3], &[Var::Stroke], &[1.0]);
    assert_eq!(s, fmi2OK);
    assert!(d.iter().all(|x| x.is_finite()));
}

fn set_input_derivatives(f: &Fmu, vars: &[Var], values: &[f64]) -> fmi2Status {
    let refs: Vec<u32> = vars.iter().map(|&v| vr(v)).collect();
    let order = vec![1; refs.len()];
    unsafe {
        fmi2SetRealInputDerivatives(
            f.c,
            refs.as_ptr(),
            refs.len(),
            order.as_ptr(),
            values.as_ptr(),
        )
    }
}

fn output_derivatives(f: &Fmu, vars: &[Var], order: i32) -> (fmi2Status, Vec<f64>) {
    let refs: Vec<u32> = vars.iter().map(|&v| vr(v)).collect();
    let orders = vec![order; refs.len()];
    let mut out = vec![f64::NAN; refs.len()];
    let s = unsafe {
        fmi2GetRealOutputDerivatives(
            f.c,
            refs.as_ptr(),
            refs.len(),
            orders.as_ptr(),
            out.as_mut_ptr(),
        )
    };
    (s, out)
}

#[test]
fn input_derivatives_extrapolate_the_inputs_over_the_step() {
    let (_, point) = points()[0];
    let f = point.fmu();
    let (dx, dv) = (0.4, -1.0);
    assert_eq!(
        set_input_derivatives(&f, &[Var::Stroke, Var::StrokeRate], &[dx, dv]),
        fmi2OK
    );
    let h = 0.1;
    assert_eq!(f.step(0.0, h), fmi2OK);
    // The step ends at the inputs + h * their derivatives.
    let end = Point {
        stroke: point.stroke + h * dx,
        rate: point.rate + h * dv,
        ..point
    };
    assert_eq!(f.get(Var::Stroke), end.stroke);
    assert_eq!(f.get(Var::StrokeRate), end.rate);
    let reference = end.outputs();
    for (var, want) in unknowns().into_iter().zip(reference) {
        assert_eq!(f.get(var), want, "{var:?}");
    }
    // dy/dt along the inputs' line, against a central difference in time.
    let (s, dydt) = output_derivatives(&f, &unknowns(), 1);
    assert_eq!(s, fmi2OK, "{:?}", f.take_log());
    let dt = 1e-6;
    let at = |t: f64| {
        Point {
            stroke: end.stroke + t * dx,
            rate: end.rate + t * dv,
            ..end
        }
        .outputs()
    };
    let (plus, minus) = (at(dt), at(-dt));
    for (i, var) in unknowns().iter().enumerate() {
        let fd = (plus[i] - minus[i]) / (2.0 * dt);
        assert!(
            (fd - dydt[i]).abs() <= 1e-6 * fd.abs().max(dydt[i].abs()) + 1e-9,
            "d {var:?}/dt = {} vs {fd}",
            dydt[i]
        );
    }
    // Setting an input starts a new segment: held until a derivative is given again.
    assert_eq!(f.set(Var::Stroke, 0.2), fmi2OK);
    assert_eq!(f.step(h, h), fmi2OK);
    assert_eq!(f.get(Var::Stroke), 0.2);
    assert_eq!(output_derivatives(&f, &[Var::Height], 1).1[0], 0.0);
    assert_ne!(
        f.get(Var::StrokeRate),
        end.rate,
        "strokeRate keeps its own derivative"
    );
}

#[test]
fn input_and_output_derivatives_refuse_what_is_not_declared() {
    let f = Fmu::initialized();
    assert_eq!(output_derivatives(&f, &[Var::Force], 2).0, fmi2Error);
    assert!(f.last().raw.contains("maxOutputDerivativeOrder is 1"));
    let f = Fmu::initialized();
    assert_eq!(set_input_derivatives(&f, &[Var::KS], &[1.0]), fmi2Error);
    assert!(f
        .last()
        .raw
        .contains("k_s is not an input: only stroke and strokeRate have input derivatives"));
    let f = Fmu::initialized();
    assert_eq!(
        set_input_derivatives(&f, &[Var::Stroke], &[f64::NAN]),
        fmi2Error
    );
    let f = Fmu::initialized();
    assert_eq!(set_input_derivatives(&f, &[Var::Stroke], &[1e308]), fmi2OK);
    assert_eq!(f.step(0.0, 10.0), fmi2Error);
    assert!(f.last().raw.contains("extrapolated over the step"));
    // At the end of travel of a b != 1.5a gear the angles' time derivative is unbounded while
    // the stroke moves, and zero while it does not.
    let shape = Shape {
        a: 0.2,
        b: 0.4,
        l0: 0.35,
        ..Shape::NOMINAL
    };
    let f = shape.cs();
    assert_eq!(f.set(Var::Stroke, f.get(Var::Travel)), fmi2OK);
    assert_eq!(
        output_derivatives(&f, &[Var::Alpha], 1),
        (fmi2OK, vec![0.0])
    );
    assert_eq!(set_input_derivatives(&f, &[Var::Stroke], &[0.1]), fmi2OK);
    assert_eq!(output_derivatives(&f, &[Var::Alpha], 1).0, fmi2Error);
    assert!(f.last().raw.contains("d alpha / d stroke is unbounded"));
}
