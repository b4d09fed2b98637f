//! Run settings are checked when built: a bad value is the typed error naming its field.

use henon::{HenonError, Settings};

#[test]
fn bad_settings_name_the_field() {
    assert!(matches!(
        Settings::new(0.0, 1.0),
        Err(HenonError::OutOfRange { field: "dt", .. })
    ));
    assert!(matches!(
        Settings::new(f64::NAN, 1.0),
        Err(HenonError::OutOfRange { field: "dt", .. })
    ));
    assert!(matches!(
        Settings::new(0.1, f64::INFINITY),
        Err(HenonError::OutOfRange { field: "t_end", .. })
    ));
    let s = Settings::new(0.1, 1.0).unwrap();
    assert!(s.clone().with_divergence_bound(f64::NAN).is_err());
    assert!(s.clone().with_max_events_per_step(0).is_err());
    assert!(s.with_max_subdivisions(41).is_err());
}
