//! The layer's random call-sequence harness (`fmi_testing::harness`) on this
//! FMU: `FMU_FUZZ_SEQUENCES` and `FMU_FUZZ_SEED` set the run, `-- --ignored` runs 10^6.

#[test]
fn random_call_sequences_never_crash_and_answer_per_the_standard() {
    fmi_testing::harness::run::<gear_stroke::GearStroke>(100_000);
}

#[test]
#[ignore = "long: 10^6 sequences"]
fn a_million_random_call_sequences() {
    fmi_testing::harness::run::<gear_stroke::GearStroke>(1_000_000);
}
