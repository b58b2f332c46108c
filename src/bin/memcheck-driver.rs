//! A C-API driver for memory checkers: loads the packaged FMU with dlopen
//! and exercises every kind of call, good and bad, on several instances.
//! `scripts/memcheck` runs it under valgrind memcheck; the test suite does
//! too when valgrind is installed (tests/memcheck.rs).
#![deny(unsafe_code)]
use fmi_importer::fmi2::{Fmu, ERROR, FATAL, WARNING};
use std::ffi::c_void;
use std::path::Path;
use std::ptr;

#[allow(unsafe_code)] // a C-API driver: every call crosses the boundary
fn main() {
    let fmu = Fmu::load(Path::new(fourbar_landing_gear::FMU_PATH)).expect("load the FMU");
    let f = &fmu.functions;
    let [load, mass, ks, defl] = ["load", "mass", "k_s", "deflection"].map(|n| fmu.vr(n));
    let mut worst = 0;
    for round in 0..3 {
        let mut a = fmu.instantiate("a", round == 1).expect("instantiate");
        let mut b = fmu.instantiate("b", false).expect("instantiate");
        assert!(a.set_real(&[ks], &[8e4]) <= WARNING);
        assert!(a.initialize() <= WARNING && b.initialize() <= WARNING);
        let mut t = 0.0;
        for i in 0..200 {
            let w = 40.0 * i as f64;
            worst = worst
                .max(a.set_real(&[load], &[w]))
                .max(b.set_real(&[load], &[w * 0.5]));
            worst = worst.max(a.do_step(t, 0.01)).max(b.do_step(t, 0.01));
            t += 0.01;
            let mut y = [0.0; 2];
            a.get_real(&[defl, mass], &mut y);
        }
        unsafe {
            // FMU states: get, serialize, corrupt, deserialize, set, free.
            let mut state: *mut c_void = ptr::null_mut();
            assert!((f.fmi2GetFMUstate)(a.c, &mut state) <= WARNING);
            let mut size = 0;
            (f.fmi2SerializedFMUstateSize)(a.c, state, &mut size);
            let mut bytes = vec![0i8; size];
            (f.fmi2SerializeFMUstate)(a.c, state, bytes.as_mut_ptr(), size);
            let mut copy: *mut c_void = ptr::null_mut();
            assert!((f.fmi2DeSerializeFMUstate)(b.c, bytes.as_ptr(), size, &mut copy) <= WARNING);
            bytes[size / 2] ^= 4;
            let mut bad: *mut c_void = ptr::null_mut();
            assert_eq!(
                (f.fmi2DeSerializeFMUstate)(b.c, bytes.as_ptr(), size - 3, &mut bad),
                ERROR
            );
            (f.fmi2Reset)(b.c);
            assert!((f.fmi2SetFMUstate)(b.c, copy) <= WARNING);
            (f.fmi2FreeFMUstate)(a.c, &mut state);
            (f.fmi2FreeFMUstate)(b.c, &mut copy);
            // Derivatives.
            let mut d = [0.0];
            (f.fmi2GetDirectionalDerivative)(b.c, &defl, 1, &load, 1, &1.0, d.as_mut_ptr());
            (f.fmi2SetRealInputDerivatives)(b.c, &load, 1, &1, &10.0);
            (f.fmi2GetRealOutputDerivatives)(b.c, &defl, 1, &1, d.as_mut_ptr());
            // Bad input: NaN, a NULL array, an illegal call, then reset and reuse.
            assert_eq!(a.set_real(&[mass], &[f64::NAN]), ERROR);
            assert_eq!((f.fmi2GetReal)(a.c, &defl, 1, ptr::null_mut()), ERROR);
            assert_eq!((f.fmi2EnterInitializationMode)(a.c), ERROR);
            assert!(a.reset() <= WARNING && a.initialize() <= WARNING);
        }
        let log = a.take_log().len() + b.take_log().len();
        assert!(log > 0, "messages reach the logger");
        drop(a);
        drop(b);
    }
    // Model Exchange instance.
    let mut me = fmu
        .instantiate_with("me", &fmu.md.guid, 0, false)
        .expect("Model Exchange instance");
    assert!(me.initialize() <= WARNING);
    unsafe {
        (f.fmi2EnterContinuousTimeMode)(me.c);
        let mut z = [0.0; 2];
        (f.fmi2SetTime)(me.c, 0.5);
        (f.fmi2GetEventIndicators)(me.c, z.as_mut_ptr(), 2);
        (f.fmi2EnterEventMode)(me.c);
    }
    // A refused instantiation allocates nothing that stays.
    assert!(fmu.instantiate_with("x", "{bad}", 1, false).is_err());
    assert!(worst < FATAL);
    println!("memcheck-driver: done (worst step status {worst})");
}
