//! TOML link tables: written and read back, the PUMA (standard DH, actuators, base) and the UR5
//! from URDF (placements, tool) are the same arms; malformed tables are refused with the reason.

use ricon::arm::link_table::{read, write};
use ricon::arm::models::puma560;
use ricon::arm::urdf::from_urdf;
use ricon::Error;

#[test]
fn written_tables_read_back_to_the_same_arm() {
    let text = std::fs::read_to_string(format!(
        "{}/../../python/ricon/data/urdf/ur5_robot.urdf",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    let ur5 = from_urdf(&text, "ur5", Some("base_link"), Some("tool0")).unwrap();
    let mut puma = puma560();
    let mut base = nalgebra::Matrix4::identity();
    base[(2, 3)] = 0.67;
    puma.set_base(&base).unwrap();
    for arm in [puma, ur5] {
        let table = write(&arm).unwrap();
        let back = read(&table, "written.toml").unwrap();
        assert_eq!(back.links(), arm.links());
        assert_eq!(back.base(), arm.base());
        assert_eq!(back.tool(), arm.tool());
        assert_eq!(back.name, arm.name);
    }
}

#[test]
fn malformed_tables_are_refused_with_the_reason() {
    let detail = |text: &str| match read(text, "bad.toml") {
        Err(Error::Model { detail }) => detail,
        other => panic!("{other:?}"),
    };
    let row = |extra: &str| {
        format!("name = \"x\"\ndof = 1\n[[link]]\nform = \"dh\"\nkind = \"revolute\"\n{extra}")
    };
    assert!(detail(&row("a = 0\nalpha = 0\nd = 0\n")).contains("needs theta"));
    assert!(detail(&row("a = 0\nalpha = 0\nd = 0\ntheta = 0\ncolour = 1\n")).contains("colour"));
    let one = "name = \"x\"\ndof = 1\n[[link]]\n";
    assert!(detail(&format!("{one}form = \"dh\"\nkind = \"ball\"\n")).contains("ball"));
    assert!(detail(&format!("{one}form = \"zz\"\nkind = \"revolute\"\n")).contains("zz"));
    assert!(detail("name = \"x\"\ndof = 0\nlink = []\n").contains("at least one link"));
    assert!(detail("name = [\n").contains("bad.toml"));
}

#[test]
fn a_table_cut_short_is_refused() {
    // Cut the PUMA's table after its third link: every remaining line is valid TOML, and the
    // declared joint count is what tells the loss.
    let table = write(&puma560()).unwrap();
    let fourth = table.match_indices("[[link]]").nth(3).unwrap().0;
    match read(&table[..fourth], "cut.toml") {
        Err(Error::Model { detail }) => {
            assert!(detail.contains("dof = 6 but the file has 3"), "{detail}")
        }
        other => panic!("{other:?}"),
    }
    let without = table.replacen("dof = 6\n", "", 1);
    assert!(
        matches!(read(&without, "old.toml"), Err(Error::Model { detail }) if detail.contains("dof"))
    );
}
