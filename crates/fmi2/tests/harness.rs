//! The random call-sequence harness (`fmi_testing::harness`) on the layer's
//! test model, which has what the gear models lack: a continuous state, an
//! Integer and a Boolean parameter. `-- --ignored` runs 10^6 sequences.
mod mock;

#[test]
fn random_call_sequences_never_crash_and_answer_per_the_standard() {
    fmi_testing::harness::run::<mock::Mock>(100_000);
}

#[test]
#[ignore = "long: 10^6 sequences"]
fn a_million_random_call_sequences() {
    fmi_testing::harness::run::<mock::Mock>(1_000_000);
}
