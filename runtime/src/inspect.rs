//! Element inspection: one generated kernel evaluated at a state given as
//! JSON, for `flexbeam element`. Researchers use it to look at an element's
//! residual and matrices; nothing here assembles or integrates.

use flexbeam_generated::{
    Axis, BeamElement, ElementInputs, ElementKind, Field, Fields, Flow, Kinematics, Motion,
    Section, with_variant_at,
};
use serde_json::{Map, Value, json};

/// Why an inspection input was refused.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum InspectError {
    /// The input is not a JSON object.
    #[error("the element input must be a JSON object, got {0}")]
    NotAnObject(String),
    /// A key that is not part of the input format.
    #[error(
        "unknown key `{key}`{}; allowed keys: {allowed}",
        suggestion.as_ref().map_or_else(String::new, |s| format!(" (did you mean `{s}`?)"))
    )]
    UnknownKey {
        /// The key.
        key: String,
        /// The closest allowed key, if one is close (a likely typo).
        suggestion: Option<String>,
        /// The allowed keys.
        allowed: String,
    },
    /// A required key is absent.
    #[error("missing key `{key}`: {why}")]
    Missing {
        /// The key.
        key: String,
        /// Why it is needed.
        why: String,
    },
    /// A key has a value of the wrong kind or range.
    #[error("key `{key}` = {value}: {allowed}")]
    BadValue {
        /// The key.
        key: String,
        /// The value as given.
        value: String,
        /// What is allowed.
        allowed: String,
    },
    /// The variant asked for is generated but not in this build.
    #[error(transparent)]
    NotBuilt(#[from] crate::system::NotBuilt),
    /// No generated variant for the request.
    #[error(
        "no generated element for fields {fields}, element {element}, kinematics {kinematics}, order {order}; \
         the orders of {kinematics} are {}",
        kinematics.orders().iter().map(u8::to_string).collect::<Vec<_>>().join(", ")
    )]
    NoVariant {
        /// Fields asked for.
        fields: Fields,
        /// Element asked for.
        element: ElementKind,
        /// Strain measures asked for.
        kinematics: Kinematics,
        /// Order asked for.
        order: u8,
    },
}

const SCALARS: [&str; 15] = [
    "l", "x_a", "l_dot", "l_ddot", "x_a_dot", "x_a_ddot", "V", "V_dot", "E", "G", "rho", "A", "Iy",
    "Iz", "J",
];
const VECTORS3: [&str; 4] = ["omega", "omega_dot", "a_g", "g"];
const STATES: [&str; 3] = ["q", "q_dot", "q_ddot"];
/// The second moments of area by the axis a field bends the section about:
/// the key, and why a variant bending about it needs it.
const SECOND_MOMENTS: [(Axis, &str, &str); 2] = [
    (Axis::Z, "Iz", "bending in the x-y plane needs I_z"),
    (Axis::Y, "Iy", "bending in the x-z plane needs I_y"),
];

fn number(key: &str, v: &Value) -> Result<f64, InspectError> {
    match v.as_f64() {
        Some(x) if x.is_finite() => Ok(x),
        _ => Err(InspectError::BadValue {
            key: key.into(),
            value: v.to_string(),
            allowed: "a finite number".into(),
        }),
    }
}

fn numbers(key: &str, v: &Value, len: usize) -> Result<Vec<f64>, InspectError> {
    let bad = || InspectError::BadValue {
        key: key.into(),
        value: v.to_string(),
        allowed: format!("an array of {len} finite numbers"),
    };
    let a = v.as_array().ok_or_else(bad)?;
    if a.len() != len {
        return Err(bad());
    }
    a.iter()
        .map(|x| number(key, x).map_err(|_| bad()))
        .collect()
}

struct Reader<'a>(&'a Map<String, Value>);

impl Reader<'_> {
    fn scalar_or_zero(&self, key: &str) -> Result<f64, InspectError> {
        self.0.get(key).map_or(Ok(0.0), |v| number(key, v))
    }
    fn positive(&self, key: &str, why: &str) -> Result<f64, InspectError> {
        let v = self.0.get(key).ok_or_else(|| InspectError::Missing {
            key: key.into(),
            why: why.into(),
        })?;
        let x = number(key, v)?;
        if x <= 0.0 {
            return Err(InspectError::BadValue {
                key: key.into(),
                value: v.to_string(),
                allowed: "a positive number".into(),
            });
        }
        Ok(x)
    }
    fn vector3(&self, key: &str) -> Result<[f64; 3], InspectError> {
        match self.0.get(key) {
            None => Ok([0.0; 3]),
            Some(v) => {
                let a = numbers(key, v, 3)?;
                Ok([a[0], a[1], a[2]])
            }
        }
    }
    fn state(&self, key: &str, n: usize) -> Result<Vec<f64>, InspectError> {
        match self.0.get(key) {
            None => Ok(vec![0.0; n]),
            Some(v) => numbers(key, v, n),
        }
    }
}

/// The kernel inputs and state read from a JSON object for a variant with
/// `ndof` unknowns and the given lateral fields (whose second moments of
/// area are required).
pub fn read_input(
    input: &Value,
    lateral: &[Field],
    ndof: usize,
    rotary_inertia: bool,
) -> Result<(ElementInputs, [Vec<f64>; 3]), InspectError> {
    let obj = input
        .as_object()
        .ok_or_else(|| InspectError::NotAnObject(input.to_string()))?;
    for key in obj.keys() {
        if !SCALARS.contains(&key.as_str())
            && !VECTORS3.contains(&key.as_str())
            && !STATES.contains(&key.as_str())
        {
            let keys: Vec<&str> = SCALARS
                .iter()
                .chain(&VECTORS3)
                .chain(&STATES)
                .copied()
                .collect();
            return Err(InspectError::UnknownKey {
                key: key.clone(),
                suggestion: crate::scene::closest(key, keys.iter().copied()).map(str::to_owned),
                allowed: keys.join(", "),
            });
        }
    }
    let r = Reader(obj);
    let bends = |axis: Axis| lateral.iter().any(|f| f.bending_axis() == Some(axis));
    let l = r.positive("l", "the element length")?;
    let e = r.positive("E", "the axial and bending stiffness need Young's modulus")?;
    let rho = r.positive("rho", "the inertia needs the density")?;
    let a = r.positive("A", "the axial stiffness and the mass need the area")?;
    let mut second_moment = [0.0; 2];
    for (k, &(axis, key, why)) in SECOND_MOMENTS.iter().enumerate() {
        if bends(axis) {
            second_moment[k] = r.positive(key, why)?;
        }
    }
    // Section keys the variant does not use are still checked if given.
    for key in ["G", "J", "Iy", "Iz"] {
        let required = SECOND_MOMENTS
            .iter()
            .any(|&(axis, k, _)| k == key && bends(axis));
        if !required && obj.contains_key(key) {
            r.positive(key, "")?;
        }
    }
    for (k, &(axis, key, _)) in SECOND_MOMENTS.iter().enumerate() {
        if !bends(axis) {
            second_moment[k] = r.scalar_or_zero(key)?;
        }
    }
    let [iz, iy] = second_moment;
    // The twist (both lateral fields: the spatial variants) needs GJ.
    let gj = if lateral.len() == 2 {
        r.positive("G", "the twist needs the shear modulus")?
            * r.positive("J", "the twist needs the torsion constant")?
    } else {
        r.scalar_or_zero("G")? * r.scalar_or_zero("J")?
    };
    let section = Section {
        ea: e * a,
        eiy: e * iy,
        eiz: e * iz,
        gj,
        rho_a: rho * a,
        rho_ip: rho * (iy + iz),
        rho_iy: if rotary_inertia { rho * iy } else { 0.0 },
        rho_iz: if rotary_inertia { rho * iz } else { 0.0 },
    };
    let inputs = ElementInputs {
        l,
        x_a: r.scalar_or_zero("x_a")?,
        section,
        motion: Motion {
            omega: r.vector3("omega")?,
            omega_dot: r.vector3("omega_dot")?,
            a_g: r.vector3("a_g")?,
            g: r.vector3("g")?,
        },
        flow: Flow {
            l_dot: r.scalar_or_zero("l_dot")?,
            l_ddot: r.scalar_or_zero("l_ddot")?,
            x_a_dot: r.scalar_or_zero("x_a_dot")?,
            x_a_ddot: r.scalar_or_zero("x_a_ddot")?,
            v: r.scalar_or_zero("V")?,
            v_dot: r.scalar_or_zero("V_dot")?,
        },
    };
    let state = [
        r.state("q", ndof)?,
        r.state("q_dot", ndof)?,
        r.state("q_ddot", ndof)?,
    ];
    Ok((inputs, state))
}

fn rows(m: &[f64], n: usize) -> Value {
    Value::Array(m.chunks(n).map(|r| json!(r)).collect())
}

fn evaluate<K: BeamElement>(
    input: &Value,
    name: &str,
    rotary_inertia: bool,
) -> Result<Value, InspectError> {
    let n = K::NDOF;
    let (e, [q, q_dot, q_ddot]) = read_input(input, K::LATERAL, n, rotary_inertia)?;
    let mut r = vec![0.0; n];
    K::residual(&e, &q, &q_dot, &q_ddot, &mut r);
    let (mut d_q, mut d_qd, mut m) = (vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n * n]);
    K::tangents(&e, &q, &mut d_q, &mut d_qd, &mut m);
    let dofs: Vec<String> = ["a", "b"]
        .iter()
        .flat_map(|end| K::DOFS.iter().map(move |d| format!("{}_{end}", d.name)))
        .collect();
    Ok(json!({
        "variant": name,
        "dofs": dofs,
        "residual": r,
        "d_residual_d_q": rows(&d_q, n),
        "d_residual_d_qdot": rows(&d_qd, n),
        "mass": rows(&m, n),
    }))
}

/// [`inspect_with`] without the bending rotary inertia (the polar part of a
/// spatial variant's twist is always there).
///
/// # Errors
/// As [`inspect_with`].
pub fn inspect(
    fields: Fields,
    element: ElementKind,
    kinematics: Kinematics,
    order: u8,
    input: &Value,
) -> Result<Value, InspectError> {
    inspect_with(fields, element, kinematics, order, None, false, input)
}

/// Evaluates the generated variant `(fields, element, kinematics, order)` at
/// the state in `input` and returns the JSON report of `flexbeam element`;
/// `rotation_order` picks the measures' rotation order p (`None`: the
/// family's default), `rotary_inertia` adds the sections' bending rotary
/// inertia ρI_y, ρI_z (both read by the spatial variants only).
pub fn inspect_with(
    fields: Fields,
    element: ElementKind,
    kinematics: Kinematics,
    order: u8,
    rotation_order: Option<u8>,
    rotary_inertia: bool,
    input: &Value,
) -> Result<Value, InspectError> {
    let p = rotation_order.unwrap_or(kinematics.default_rotation_order_of(fields, order));
    let no_variant = || InspectError::NoVariant {
        fields,
        element,
        kinematics,
        order,
    };
    let variant = flexbeam_generated::GENERATED
        .iter()
        .find(|v| {
            v.fields == fields
                && v.element == element
                && v.kinematics == kinematics
                && v.rotation_order == p
                && v.order == order
        })
        .ok_or_else(no_variant)?;
    crate::system::NotBuilt::check(variant)?;
    let name = variant.to_string();
    with_variant_at!(fields, element, kinematics, p, order, K => evaluate::<K>(input, &name, rotary_inertia))
        .ok_or_else(no_variant)?
}

#[cfg(test)]
mod tests {
    use super::*;

    fn base() -> Value {
        json!({"l": 0.5, "E": 7e10, "rho": 2700.0, "A": 4e-4, "Iz": 2e-7})
    }

    /// The spatial element takes the same input with G, J and both second
    /// moments; `--rotary-inertia` adds the bending part to the mass. At
    /// rest its mass on the twist of a plain element is the consistent
    /// mass of a linear rod, ρ(I_y + I_z) l/6 · [2 1; 1 2].
    #[cfg(feature = "spatial")]
    #[test]
    fn the_spatial_element_reads_the_twist_constants() {
        let mut v = base();
        v["G"] = json!(2.6e10);
        v["J"] = json!(4e-7);
        v["Iy"] = json!(1e-7);
        let run = |rotary| {
            inspect_with(
                Fields::Xyz,
                ElementKind::Plain,
                Kinematics::SmallStrain,
                6,
                None,
                rotary,
                &v,
            )
            .unwrap()
        };
        let out = run(false);
        let dofs: Vec<&str> = out["dofs"]
            .as_array()
            .unwrap()
            .iter()
            .map(|d| d.as_str().unwrap())
            .collect();
        assert_eq!(&dofs[..6], ["u_a", "v_a", "v_x_a", "w_a", "w_x_a", "phi_a"]);
        let mass = |out: &Value, i: usize, j: usize| out["mass"][i][j].as_f64().unwrap();
        let polar = 2700.0 * (2e-7 + 1e-7) * 0.5;
        assert!((mass(&out, 5, 5) / (polar / 3.0) - 1.0).abs() < 1e-12);
        assert!((mass(&out, 5, 11) / (polar / 6.0) - 1.0).abs() < 1e-12);
        // The rotation order p = 2 of the same family (a series, orders 3
        // and 4) is its own variant.
        let p2 = inspect_with(
            Fields::Xyz,
            ElementKind::Plain,
            Kinematics::SmallStrain,
            4,
            Some(2),
            false,
            &v,
        )
        .unwrap();
        assert_eq!(p2["variant"], "xyz plain small-strain p = 2 order 4");
        assert_eq!(out["variant"], "xyz plain small-strain order 6");
        // The bending rotary inertia adds to the slopes' mass.
        assert!(mass(&run(true), 2, 2) > mass(&out, 2, 2));
        v.as_object_mut().unwrap().remove("J");
        let e = inspect(
            Fields::Xyz,
            ElementKind::Plain,
            Kinematics::SmallStrain,
            6,
            &v,
        );
        assert!(
            matches!(&e, Err(InspectError::Missing { key, .. }) if key == "J"),
            "{e:?}"
        );
    }

    #[test]
    fn missing_and_non_positive_section_keys_are_named() {
        let mut v = base();
        v.as_object_mut().unwrap().remove("Iz");
        let e = inspect(
            Fields::Xy,
            ElementKind::Plain,
            Kinematics::SmallStrain,
            2,
            &v,
        )
        .unwrap_err();
        assert!(
            matches!(&e, InspectError::Missing { key, .. } if key == "Iz"),
            "{e}"
        );
        let mut v = base();
        v["A"] = json!(-1.0);
        let e = inspect(
            Fields::Xy,
            ElementKind::Plain,
            Kinematics::SmallStrain,
            2,
            &v,
        )
        .unwrap_err();
        assert!(
            matches!(&e, InspectError::BadValue { key, .. } if key == "A"),
            "{e}"
        );
        // x-z bending needs I_y.
        let e = inspect(
            Fields::Xz,
            ElementKind::Plain,
            Kinematics::SmallStrain,
            2,
            &base(),
        )
        .unwrap_err();
        assert!(
            matches!(&e, InspectError::Missing { key, .. } if key == "Iy"),
            "{e}"
        );
    }

    #[test]
    fn unknown_keys_and_wrong_lengths_are_refused() {
        let mut v = base();
        v["omgea"] = json!([0, 0, 1]);
        let e = inspect(
            Fields::Xy,
            ElementKind::Plain,
            Kinematics::SmallStrain,
            2,
            &v,
        )
        .unwrap_err();
        assert!(
            e.to_string()
                .starts_with("unknown key `omgea` (did you mean `omega`?)"),
            "{e}"
        );
        // Nothing close: no suggestion.
        let mut v = base();
        v["frequency"] = json!(1.0);
        let e = inspect(
            Fields::Xy,
            ElementKind::Plain,
            Kinematics::SmallStrain,
            2,
            &v,
        )
        .unwrap_err();
        assert!(!e.to_string().contains("did you mean"), "{e}");
        let mut v = base();
        v["q"] = json!([0.0, 1.0]);
        let e = inspect(
            Fields::Xy,
            ElementKind::CubicAxial,
            Kinematics::SmallStrain,
            4,
            &v,
        )
        .unwrap_err();
        assert!(e.to_string().contains("8 finite numbers"), "{e}");
        assert!(matches!(
            inspect(
                Fields::Xy,
                ElementKind::Plain,
                Kinematics::SmallStrain,
                5,
                &base()
            ),
            Err(InspectError::NoVariant { .. })
        ));
    }

    /// Euler-Bernoulli stiffness 12 EI/l³ (any structural-matrix textbook).
    #[test]
    fn report_has_the_textbook_bending_stiffness() {
        let out = inspect(
            Fields::Xy,
            ElementKind::Plain,
            Kinematics::SmallStrain,
            2,
            &base(),
        )
        .unwrap();
        assert_eq!(
            out["dofs"],
            json!(["u_a", "v_a", "v_x_a", "u_b", "v_b", "v_x_b"])
        );
        let k11 = out["d_residual_d_q"][1][1].as_f64().unwrap();
        let expect = 12.0 * 7e10 * 2e-7 / 0.5f64.powi(3);
        assert!((k11 - expect).abs() < 1e-12 * expect, "{k11} vs {expect}");
        assert_eq!(out["residual"].as_array().unwrap().len(), 6);
    }
}
