//! Columnar recorder: named f64 columns appended row by row, returned as plain vectors.

use std::collections::BTreeMap;

#[derive(Debug, Clone, Default)]
pub struct Recorder {
    names: Vec<&'static str>,
    columns: Vec<Vec<f64>>,
}

impl Recorder {
    pub fn new(names: &[&'static str]) -> Self {
        Recorder {
            names: names.to_vec(),
            columns: vec![Vec::new(); names.len()],
        }
    }

    /// Append one row; `values` must follow the column order given to `new`.
    pub fn push(&mut self, values: &[f64]) {
        debug_assert_eq!(values.len(), self.columns.len());
        for (c, v) in self.columns.iter_mut().zip(values) {
            c.push(*v);
        }
    }

    /// Room for `rows` more rows, refused (naming `field` = `value`) above the buffer limit
    /// or when the memory is not there, so a long run fails before it starts.
    pub fn try_reserve(
        &mut self,
        field: &str,
        value: impl std::fmt::Display + Copy,
        rows: usize,
    ) -> crate::FfResult<()> {
        let total = (self.len() + rows) as f64;
        crate::limits::check_rows(field, value, total, 8 * self.columns.len())?;
        for c in &mut self.columns {
            crate::limits::reserve(c, field, value, rows)?;
        }
        Ok(())
    }

    pub fn len(&self) -> usize {
        self.columns.first().map_or(0, |c| c.len())
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    pub fn names(&self) -> &[&'static str] {
        &self.names
    }

    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.names
            .iter()
            .position(|n| *n == name)
            .map(|k| self.columns[k].as_slice())
    }

    pub fn into_map(self) -> BTreeMap<String, Vec<f64>> {
        self.names
            .into_iter()
            .map(String::from)
            .zip(self.columns)
            .collect()
    }
}
