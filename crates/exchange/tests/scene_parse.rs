use rcsph_exchange::Scene;
use std::path::Path;

fn k2000() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../workflows/k2000-4.4.toml")
}

/// The K2000 workflow scene with `extra` overrides (`key=value`, as `--set` takes them).
fn with(extra: &[&str]) -> Result<Scene, rcsph_exchange::scene::SceneError> {
    let sets: Vec<String> = extra.iter().map(|s| s.to_string()).collect();
    Scene::from_file(&k2000(), &sets)
}

#[test]
fn k2000_parses_and_round_trips() {
    let s = Scene::from_file(&k2000(), &[]).unwrap();
    assert_eq!(s.beam.as_ref().unwrap().bars.len(), 4);
    let text = s.to_toml_string();
    let back = Scene::from_toml_str(&text, "roundtrip", &[]).unwrap();
    assert_eq!(s, back);
}

#[test]
fn overrides_apply() {
    let s = Scene::from_file(
        &k2000(),
        &[
            "numerics.dx=0.02".into(),
            "model.symmetry=quarter".into(),
            "impactor.mass=150".into(),
        ],
    )
    .unwrap();
    assert_eq!(s.numerics.dx, 0.02);
    assert_eq!(s.model.symmetry, rcsph_exchange::scene::Symmetry::Quarter);
    assert_eq!(s.impactor.unwrap().mass, 150.0);
}

#[test]
fn errors_name_key_and_value() {
    let text = std::fs::read_to_string(k2000()).unwrap();
    for (bad, key) in [
        (text.replace("eta = 1.3", "etaa = 1.3"), "numerics.etaa"),
        (
            text.replace("poisson_ratio = 0.17", "poisson_ratioo = 0.17"),
            "materials.concrete.poisson_ratioo",
        ),
        (
            text.replace("symmetry = \"half\"", "symmetry = \"third\""),
            "model.symmetry",
        ),
        (text.replace("dx = 0.01", "dx = \"big\""), "numerics.dx"),
        (text.replace("mass = 300.0", ""), "impactor.mass"),
    ] {
        let e = Scene::from_toml_str(&bad, "k.toml", &[]).unwrap_err();
        println!("{e}");
        assert_eq!(e.key, key, "{e}");
    }
}

#[test]
fn crack_closure_by_opening_needs_the_crack_reading() {
    let s = with(&["model.crack_closure=opening"]).unwrap();
    assert_eq!(
        s.model.crack_closure,
        rcsph_exchange::scene::CrackClosure::Opening
    );
    let e = with(&["model.crack_closure=opening", "model.tension_damage=scalar"]).unwrap_err();
    assert_eq!(e.key, "model.crack_closure", "{e}");
    assert!(e.to_string().contains("\"crack\""), "{e}");
    let e = with(&["model.crack_closure=later"]).unwrap_err();
    assert_eq!(e.key, "model.crack_closure", "{e}");
    // The fixed crack keeps its openings anyway; saying so is not an error.
    let s = with(&[
        "model.crack_closure=opening",
        "model.tension_damage=fixed_crack",
    ])
    .unwrap();
    assert_eq!(
        s.model.tension_damage,
        rcsph_exchange::scene::TensionDamage::FixedCrack
    );
    // Its interlock law needs a positive aggregate size (default 20 mm).
    assert_eq!(
        match &s.materials["concrete"] {
            rcsph_exchange::scene::MaterialSpec::Dppc(d) => d.aggregate_size,
            _ => f64::NAN,
        },
        0.02
    );
    let e = with(&["materials.concrete.aggregate_size=0"]).unwrap_err();
    assert_eq!(e.key, "materials.concrete.aggregate_size", "{e}");
    let e = with(&["model.tension_damage=fixed"]).unwrap_err();
    assert_eq!(e.key, "model.tension_damage", "{e}");
    assert!(e.to_string().contains("fixed_crack"), "{e}");
}

/// docs/model.md 23: bars straining along their own line need the volume form and the plain
/// gradient; the default is not written into the scene (files without the option read as
/// before), the option is, and both round-trip.
#[test]
fn bar_strain_line_needs_the_volume_form_and_round_trips() {
    use rcsph_exchange::scene::BarStrain;
    let s = with(&[]).unwrap();
    assert_eq!(s.model.bar_strain, BarStrain::Neighbourhood);
    assert!(!s.to_toml_string().contains("bar_strain"));
    let s = with(&["model.bar_strain=line"]).unwrap();
    assert_eq!(s.model.bar_strain, BarStrain::Line);
    let text = s.to_toml_string();
    assert!(text.contains("bar_strain = \"line\""), "{text}");
    assert_eq!(Scene::from_toml_str(&text, "roundtrip", &[]).unwrap(), s);
    for bad in [
        "numerics.stress_form=density",
        "numerics.kernel_correction=true",
    ] {
        let e = with(&["model.bar_strain=line", bad]).unwrap_err();
        assert_eq!(e.key, "model.bar_strain", "{e}");
        assert!(e.to_string().contains("volume"), "{e}");
    }
    let e = with(&["model.bar_strain=own"]).unwrap_err();
    assert_eq!(e.key, "model.bar_strain", "{e}");
}

/// docs/model.md 24: the bars' hourglass factor is left out of the written scene when off (its
/// default, which the workflow scene overrides),
/// round-trips when on, and outside 0..10 is refused with the key, the value and the range.
#[test]
fn bar_hourglass_round_trips_and_is_bounded() {
    // The workflow scene sets 1 (since 2026-12-24 evening); without the key it is off.
    assert_eq!(with(&[]).unwrap().model.bar_hourglass, 1.0);
    let s = with(&["model.bar_hourglass="]).unwrap();
    assert_eq!(s.model.bar_hourglass, 0.0);
    assert!(!s.to_toml_string().contains("bar_hourglass"));
    let s = with(&["model.bar_hourglass=1.5"]).unwrap();
    let text = s.to_toml_string();
    assert!(text.contains("bar_hourglass = 1.5"), "{text}");
    assert_eq!(Scene::from_toml_str(&text, "roundtrip", &[]).unwrap(), s);
    for bad in ["-0.1", "11", "nan"] {
        let e = with(&[&format!("model.bar_hourglass={bad}")]).unwrap_err();
        assert_eq!(e.key, "model.bar_hourglass", "{e}");
        assert!(e.to_string().contains("0 (off, the default) to 10"), "{e}");
    }
}

/// docs/model.md 22: the steel's Cowper-Symonds law takes both parameters or neither, each
/// positive, and goes through `--set` and the embedded scene's round trip.
#[test]
fn cowper_symonds_takes_both_parameters_or_neither() {
    // From the scene without the law (`KEY=` removes a key), whatever the file says.
    let with = |extra: &[&str]| {
        let sets: Vec<String> = [
            "materials.steel.cowper_symonds_c=",
            "materials.steel.cowper_symonds_p=",
        ]
        .iter()
        .chain(extra)
        .map(|s| s.to_string())
        .collect();
        Scene::from_file(&k2000(), &sets)
    };
    let s = with(&[
        "materials.steel.cowper_symonds_c=40.4",
        "materials.steel.cowper_symonds_p=5",
    ])
    .unwrap();
    let back = Scene::from_toml_str(&s.to_toml_string(), "roundtrip", &[]).unwrap();
    assert_eq!(s, back);
    match &back.materials["steel"] {
        rcsph_exchange::scene::MaterialSpec::VonMises(v) => {
            assert_eq!(
                (v.cowper_symonds_c, v.cowper_symonds_p),
                (Some(40.4), Some(5.0))
            );
        }
        other => panic!("steel is {other:?}"),
    }
    for (sets, key, says) in [
        (
            &["materials.steel.cowper_symonds_c=40.4"][..],
            "materials.steel.cowper_symonds_c",
            "cowper_symonds_p",
        ),
        (
            &["materials.steel.cowper_symonds_p=5"][..],
            "materials.steel.cowper_symonds_p",
            "cowper_symonds_c",
        ),
        (
            &[
                "materials.steel.cowper_symonds_c=-1",
                "materials.steel.cowper_symonds_p=5",
            ][..],
            "materials.steel.cowper_symonds_c",
            "> 0",
        ),
    ] {
        let e = with(sets).unwrap_err();
        assert_eq!(e.key, key, "{e}");
        assert!(e.to_string().contains(says), "{e}");
    }
}

/// `--set KEY=` (nothing after the `=`) removes KEY, so its default applies: the way to turn
/// off an option the scene file sets; removing one of the rate law's pair leaves the other
/// alone, which the check refuses; an array entry cannot be removed; `KEY=""` is the empty
/// string, not a removal.
#[test]
fn an_empty_override_removes_the_key() {
    let law = [
        "materials.steel.cowper_symonds_c=40.4",
        "materials.steel.cowper_symonds_p=5",
    ];
    let rate = |s: &Scene| match &s.materials["steel"] {
        rcsph_exchange::scene::MaterialSpec::VonMises(v) => {
            (v.cowper_symonds_c, v.cowper_symonds_p)
        }
        other => panic!("steel is {other:?}"),
    };
    let on = with(&law).unwrap();
    assert_eq!(rate(&on), (Some(40.4), Some(5.0)));
    let off = with(&[
        law[0],
        law[1],
        "materials.steel.cowper_symonds_c=",
        "materials.steel.cowper_symonds_p=",
    ])
    .unwrap();
    assert_eq!(rate(&off), (None, None));
    assert!(!off.to_toml_string().contains("cowper_symonds"));
    // A key the file does not have is left so.
    assert_eq!(with(&["model.no_such_key="]).unwrap(), with(&[]).unwrap());
    let e = with(&[law[0], law[1], "materials.steel.cowper_symonds_p="]).unwrap_err();
    assert_eq!(e.key, "materials.steel.cowper_symonds_c", "{e}");
    assert!(e.to_string().contains("both or neither"), "{e}");
    let e = with(&["beam.bars.0="]).unwrap_err();
    assert_eq!(e.key, "beam.bars.0", "{e}");
    assert!(e.to_string().contains("cannot be removed"), "{e}");
    let e = with(&["title=\"\""]).map(|s| s.title);
    assert_eq!(e.ok().as_deref(), Some(""));
}

/// docs/model.md 25: the crushing reading defaults to METHOD.md's and is then left out of the
/// written scene; the specimen scene's `"eps_cru"` round-trips; an unknown value is refused with
/// the key and both valid values.
#[test]
fn crushing_strain_round_trips_and_names_its_choices() {
    use rcsph_exchange::scene::CrushingStrain;
    for unset in [
        "model.crushing_strain=",
        "model.crushing_strain=sqrt_eps_cru",
    ] {
        let s = with(&[unset]).unwrap();
        assert_eq!(
            s.model.crushing_strain,
            CrushingStrain::SqrtEpsCru,
            "{unset}"
        );
        assert!(!s.to_toml_string().contains("crushing_strain"), "{unset}");
    }
    let s = with(&[]).unwrap();
    assert_eq!(
        s.model.crushing_strain,
        CrushingStrain::EpsCru,
        "the scene's, since 2026-12-25"
    );
    let text = s.to_toml_string();
    assert!(text.contains("crushing_strain = \"eps_cru\""), "{text}");
    assert_eq!(Scene::from_toml_str(&text, "roundtrip", &[]).unwrap(), s);
    let e = with(&["model.crushing_strain=linear"]).unwrap_err();
    assert_eq!(e.key, "model.crushing_strain", "{e}");
    let msg = e.to_string();
    assert!(
        msg.contains("sqrt_eps_cru") && msg.contains("eps_cru"),
        "{msg}"
    );
}
