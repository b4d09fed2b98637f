//! One quantity, one record: the `linear` and `ch4` targets (which both need A1's and A2's
//! flutter speeds) record every id once between them. `reproduce all` refuses duplicates at
//! run time too (`reproduce::duplicate_ids`).

use reproduce::{duplicate_ids, run_target};
use studies::progress::Progress;

#[test]
fn linear_and_ch4_share_no_record_id() {
    faer::set_global_parallelism(faer::Par::Seq);
    let quiet = |t: &str| Progress::new(t, true);
    let linear = run_target("linear", &quiet("linear")).unwrap();
    let ch4 = run_target("ch4", &quiet("ch4")).unwrap();
    let dup = duplicate_ids(&[("linear", &linear), ("ch4", &ch4)]);
    assert!(dup.is_empty(), "ids recorded twice: {dup:?}");
    // ch4's figures still use the flutter speeds: the ids it depends on are linear's.
    assert!(linear.records.iter().any(|r| r.id == "A2.V_F"));
    assert!(ch4.records.iter().all(|r| r.id != "A2.V_F"));
}
