//! Keys of a rocket file set by their TOML path (`rocket.cd = 0.5`) without writing a file:
//! what the Python package's `overrides` and the page's form change. The edited text keeps
//! every line it does not touch, so a later error's position still points at the input.

use crate::ScenarioError;
use toml_edit::{DocumentMut, Item, Table, Value};

/// A value given to a rocket-file key.
#[derive(Debug, Clone, PartialEq)]
pub enum KeyValue {
    /// `true` or `false`.
    Bool(bool),
    /// A whole number.
    Integer(i64),
    /// A number.
    Float(f64),
    /// Text (a motor name, a file, a model).
    Text(String),
    /// An array of values.
    List(Vec<KeyValue>),
}

impl KeyValue {
    fn to_toml(&self) -> Result<Value, String> {
        Ok(match self {
            KeyValue::Bool(b) => Value::from(*b),
            KeyValue::Integer(i) => Value::from(*i),
            KeyValue::Float(x) if x.is_finite() => Value::from(*x),
            KeyValue::Float(x) => return Err(format!("{x} is no number a rocket file can hold")),
            KeyValue::Text(text) => Value::from(text.as_str()),
            KeyValue::List(values) => {
                let mut array = toml_edit::Array::new();
                for value in values {
                    array.push(value.to_toml()?);
                }
                Value::Array(array)
            }
        })
    }
}

/// One key to set: its dotted TOML path (a number picks one table of an array of tables
/// from 0, `part.1.length_m`) and its value.
pub type KeySetting = (String, KeyValue);

/// The rocket file `text` with each key of `settings` set (created where missing, its
/// tables too). Whether a key is one a rocket file knows is told when the result is read
/// ([`crate::prepare_from`] names the override).
///
/// ```
/// use thrust_design::{KeyValue, set_keys};
/// let text = "[rocket]\ndry_mass_kg = 0.034 # weighed\ncd = 0.45\n";
/// let edited = set_keys(text, &[("rocket.cd".into(), KeyValue::Float(0.5))])?;
/// assert_eq!(edited, "[rocket]\ndry_mass_kg = 0.034 # weighed\ncd = 0.5\n");
/// assert!(set_keys(text, &[("rocket.dry_mass_kg.x".into(), KeyValue::Integer(1))]).is_err());
/// # Ok::<(), thrust_design::ScenarioError>(())
/// ```
pub fn set_keys(text: &str, settings: &[KeySetting]) -> Result<String, ScenarioError> {
    if settings.is_empty() {
        return Ok(text.to_string());
    }
    let mut document: DocumentMut = text.parse().map_err(|e: toml_edit::TomlError| {
        ScenarioError::Invalid(format!(
            "the rocket file is no TOML, so no key can be set in it: {}",
            e.message()
        ))
    })?;
    for (path, value) in settings {
        let refused = |why: &str| ScenarioError::Invalid(format!("overrides: `{path}`: {why}"));
        let segments: Vec<&str> = path.split('.').collect();
        let Some((leaf, tables)) = segments.split_last() else {
            return Err(refused("an empty path"));
        };
        if segments.iter().any(|s| s.trim().is_empty()) {
            return Err(refused("an empty segment; give a path like rocket.cd"));
        }
        let value = value.to_toml().map_err(|e| refused(&e))?;
        let mut table: &mut Table = document.as_table_mut();
        let mut segment_index = 0;
        while segment_index < tables.len() {
            let name = tables[segment_index];
            let item = table
                .entry(name)
                .or_insert_with(|| Item::Table(Table::new()));
            table = match item {
                Item::Table(inner) => inner,
                Item::ArrayOfTables(array) => {
                    let count = array.len();
                    let index = tables
                        .get(segment_index + 1)
                        .and_then(|s| s.parse::<usize>().ok())
                        .ok_or_else(|| {
                            refused(&format!(
                                "[[{name}]] holds {count} tables: pick one by its number from 0, as {name}.0"
                            ))
                        })?;
                    segment_index += 1;
                    array.get_mut(index).ok_or_else(|| {
                        refused(&format!(
                            "[[{name}]] holds {count} tables, numbered 0 to {}",
                            count.saturating_sub(1)
                        ))
                    })?
                }
                _ => return Err(refused(&format!("`{name}` is a value, not a table"))),
            };
            segment_index += 1;
        }
        match table.get_mut(leaf) {
            Some(Item::Value(old)) => {
                // Keep the comment written after the old value.
                let decor = old.decor().clone();
                *old = value;
                *old.decor_mut() = decor;
            }
            Some(_) => return Err(refused(&format!("`{leaf}` is a table, not a value"))),
            None => {
                table.insert(leaf, Item::Value(value));
            }
        }
    }
    Ok(document.to_string())
}

/// The keys a form shows of a rocket file (the page of `thrust serve`): name, mass,
/// diameter, drag, motor, launch, wind and the first recovery device.
pub const FORM_KEYS: [&str; 14] = [
    "name",
    "rocket.dry_mass_kg",
    "rocket.diameter_m",
    "rocket.cd",
    "motor.name",
    "motor.delay_s",
    "launch.rail_length_m",
    "launch.elevation_deg",
    "launch.site_altitude_m",
    "environment.wind_mps",
    "environment.wind_from_deg",
    "recovery.0.diameter_m",
    "recovery.0.cd",
    "recovery.0.deploy",
];

/// The values the rocket file `text` gives the keys of [`FORM_KEYS`] (those it sets; a
/// rocket described by parts has no `rocket.dry_mass_kg`).
///
/// ```
/// use thrust_design::{KeyValue, form_fields};
/// let fields = form_fields("name = \"Alpha\"\n[rocket]\ncd = 0.75\n[[recovery]]\ndiameter_m = 0.3\n")?;
/// assert_eq!(fields[0], ("name".to_string(), KeyValue::Text("Alpha".into())));
/// assert!(fields.contains(&("recovery.0.diameter_m".to_string(), KeyValue::Float(0.3))));
/// # Ok::<(), thrust_design::ScenarioError>(())
/// ```
pub fn form_fields(text: &str) -> Result<Vec<KeySetting>, ScenarioError> {
    let document: DocumentMut = text.parse().map_err(|e: toml_edit::TomlError| {
        ScenarioError::Invalid(format!("the rocket file is no TOML: {}", e.message()))
    })?;
    let mut fields = Vec::new();
    for path in FORM_KEYS {
        if let Some(value) = value_at(&document, path).and_then(key_value_of) {
            fields.push((path.to_string(), value));
        }
    }
    Ok(fields)
}

fn key_value_of(value: &Value) -> Option<KeyValue> {
    Some(match value {
        Value::Boolean(b) => KeyValue::Bool(*b.value()),
        Value::Integer(i) => KeyValue::Integer(*i.value()),
        Value::Float(x) => KeyValue::Float(*x.value()),
        Value::String(text) => KeyValue::Text(text.value().clone()),
        Value::Array(items) => KeyValue::List(items.iter().filter_map(key_value_of).collect()),
        _ => return None,
    })
}

fn value_at<'a>(document: &'a DocumentMut, path: &str) -> Option<&'a Value> {
    let mut table: &Table = document.as_table();
    let mut segments = path.split('.').peekable();
    while let Some(segment) = segments.next() {
        let item = table.get(segment)?;
        if segments.peek().is_none() {
            return item.as_value();
        }
        table = match item {
            Item::Table(inner) => inner,
            Item::ArrayOfTables(array) => {
                let index = segments.next()?.parse::<usize>().ok()?;
                // A table of the array, not the array itself, holds the value.
                segments.peek()?;
                array.get(index)?
            }
            _ => return None,
        };
    }
    None
}

/// The override that a reading error blames, when it refuses a key the overrides added.
pub(crate) fn added_key_refused(
    original: &str,
    settings: &[KeySetting],
    message: &str,
) -> Option<String> {
    let refused = message.strip_prefix("unknown key `")?.split('`').next()?;
    let original: Option<DocumentMut> = original.parse().ok();
    settings
        .iter()
        .map(|(path, _)| path)
        .find(|path| {
            path.rsplit('.').next() == Some(refused)
                && original
                    .as_ref()
                    .is_none_or(|doc| value_at(doc, path).is_none())
        })
        .map(|path| format!("overrides: `{path}` is no key of a rocket file: {message}"))
}

#[cfg(test)]
#[allow(clippy::panic)]
mod tests {
    use super::*;

    fn set(text: &str, path: &str, value: KeyValue) -> Result<String, String> {
        set_keys(text, &[(path.into(), value)]).map_err(|e| e.to_string())
    }

    const ROCKET: &str = "name = \"A\"\n\n[rocket]\ncd = 0.45   # guessed\n\n[[part]]\nkind = \"nose\"\n\n[[part]]\nkind = \"fins\"\ncount = 3\n\n[launch]\nrail_length_m = 1.0\n";

    #[test]
    fn a_value_is_replaced_in_place_and_other_lines_are_kept() {
        let edited = set(ROCKET, "rocket.cd", KeyValue::Float(0.5)).unwrap_or_default();
        assert_eq!(
            edited,
            ROCKET.replace("cd = 0.45   # guessed", "cd = 0.5   # guessed")
        );
        let edited = set(ROCKET, "part.1.count", KeyValue::Integer(4)).unwrap_or_default();
        assert_eq!(edited, ROCKET.replace("count = 3", "count = 4"));
        let edited = set(ROCKET, "name", KeyValue::Text("B".into())).unwrap_or_default();
        assert!(edited.starts_with("name = \"B\"\n\n[rocket]\n"), "{edited}");
    }

    #[test]
    fn missing_keys_and_tables_are_created() {
        let edited = set(ROCKET, "launch.elevation_deg", KeyValue::Integer(85)).unwrap_or_default();
        let table: toml::Table = toml::from_str(&edited).unwrap_or_default();
        assert_eq!(table["launch"]["elevation_deg"].as_integer(), Some(85));
        assert_eq!(table["launch"]["rail_length_m"].as_float(), Some(1.0));
        let edited = set(ROCKET, "wind.speed_mps", KeyValue::Float(3.0)).unwrap_or_default();
        let table: toml::Table = toml::from_str(&edited).unwrap_or_default();
        assert_eq!(table["wind"]["speed_mps"].as_float(), Some(3.0));
        let list = KeyValue::List(vec![KeyValue::Float(1.0), KeyValue::Bool(true)]);
        let edited = set(ROCKET, "rocket.x", list).unwrap_or_default();
        assert!(edited.contains("x = [1.0, true]"), "{edited}");
    }

    #[test]
    fn paths_that_cannot_be_set_are_refused_with_why() {
        let refused = |path: &str| set(ROCKET, path, KeyValue::Integer(1)).unwrap_err();
        assert!(refused("part.2.count").contains("[[part]] holds 2 tables, numbered 0 to 1"));
        assert!(refused("part.count").contains("pick one by its number from 0"));
        assert!(refused("rocket.cd.x").contains("`cd` is a value, not a table"));
        assert!(refused("rocket").contains("`rocket` is a table, not a value"));
        assert!(refused("rocket..cd").contains("an empty segment"));
        let nan = set(ROCKET, "rocket.cd", KeyValue::Float(f64::NAN)).unwrap_err();
        assert!(nan.contains("no number a rocket file can hold"), "{nan}");
        let not_toml = set("[rocket\n", "rocket.cd", KeyValue::Integer(1)).unwrap_err();
        assert!(not_toml.contains("no TOML"), "{not_toml}");
    }

    #[test]
    fn an_unknown_key_is_blamed_on_the_override_that_added_it() {
        let settings = [("rocket.cdd".to_string(), KeyValue::Float(0.5))];
        let message = "unknown key `cdd`, expected one of `cd`";
        let blamed = added_key_refused(ROCKET, &settings, message).unwrap_or_default();
        assert!(blamed.starts_with("overrides: `rocket.cdd` is no key of a rocket file"));
        // A key already in the file is not the override's fault.
        let settings = [("rocket.cd".to_string(), KeyValue::Float(0.5))];
        assert_eq!(
            added_key_refused(ROCKET, &settings, "unknown key `cd`, ..."),
            None
        );
        assert!(value_at(&ROCKET.parse().unwrap_or_default(), "part.1.count").is_some());
        assert!(value_at(&ROCKET.parse().unwrap_or_default(), "part.2.count").is_none());
    }
}
