//! The panels' grids of numbers: rows of named drag values, laid out the same in
//! every mode.

/// One row of a grid: each number's name and its widget.
pub type Row<'a> = Vec<(&'static str, egui::DragValue<'a>)>;

/// Lays `rows` out in the grid being shown: whether any number changed.
pub fn rows(ui: &mut egui::Ui, rows: Vec<Row<'_>>) -> bool {
    let mut edited = false;
    for row in rows {
        for (name, widget) in row {
            ui.label(name);
            edited |= ui.add(widget).changed();
        }
        ui.end_row();
    }
    edited
}
