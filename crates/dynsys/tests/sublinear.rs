//! Sub-linear systems of thesis Table 4: each region's hinge stiffness and affine forcing.

use aeromodel::{AeroConfig, Preset, TypicalSection};
use dynsys::{AeroelasticModel, Freeplay, Zone};

#[test]
fn table4_regions_have_the_right_stiffness_and_forcing() {
    let s = TypicalSection::new(Preset::A3.params()).unwrap();
    let m = AeroelasticModel::from_section(&s, &AeroConfig::default()).unwrap();
    let fps = [
        Freeplay::symmetric(2, 0.2f64.to_radians()),
        Freeplay::symmetric(3, 0.4f64.to_radians()),
    ];
    let both = m.sublinear(&fps, &[Zone::Inside, Zone::Inside]).unwrap();
    assert_eq!(both.model.hinge_stiffness()[2], 0.0);
    assert_eq!(both.model.hinge_stiffness()[3], 0.0);
    assert!(both.bbar.iter().all(|&x| x == 0.0));
    let cs_in = m.sublinear(&fps, &[Zone::Inside, Zone::Right]).unwrap();
    assert_eq!(cs_in.model.hinge_stiffness()[2], 0.0);
    assert_eq!(cs_in.model.hinge_stiffness()[3], m.hinge_stiffness()[3]);
    let expect = m.freeplay_affine_forcing(&fps[1], Zone::Right).unwrap();
    assert_eq!(cs_in.bbar, expect);
    assert!(m.sublinear(&fps, &[Zone::Inside]).is_err());
}
