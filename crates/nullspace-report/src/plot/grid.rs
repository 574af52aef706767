//! Small multiples: a grid of 2D plots sized to their number, one legend row for all.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::flat::{Frame, draw_framed, titled};
use super::{DrawResult, GREY, Grid, Legend, legend};

/// Height of one row of cells in pixels (a grid of one row: [`SINGLE_ROW_HEIGHT`]).
pub const CELL_HEIGHT: u32 = 230;
/// Height of the cells of a grid with a single row (up to three plots, side by side).
pub const SINGLE_ROW_HEIGHT: u32 = 300;
/// Height of the grid's title.
const TITLE_HEIGHT: u32 = 32;

const CELL: Frame = Frame {
    title_size: 14,
    margin: 6,
    x_label_area: 34,
    y_label_area: 58,
};

/// Rows and columns of a grid of `n` plots: one row of up to three, then two, three or four
/// columns (at most four, so that a cell stays at least 240 pixels wide in a 960-pixel figure),
/// as few empty cells as that allows.
///
/// ```
/// use nullspace_report::plot::grid_shape;
/// assert_eq!(grid_shape(3), (1, 3));
/// assert_eq!(grid_shape(8), (2, 4));
/// assert_eq!(grid_shape(16), (4, 4));
/// ```
pub fn grid_shape(n: usize) -> (usize, usize) {
    let columns = match n {
        0..=3 => n,
        4 => 2,
        5 | 6 | 9 => 3,
        _ => 4,
    };
    (n.div_ceil(columns.max(1)), columns)
}

/// Height of `grid` in a figure `width` pixels wide.
pub(super) fn height(grid: &Grid, width: u32) -> u32 {
    let (rows, _) = grid_shape(grid.cells.len());
    let legend = legend::height(&legend::entries_grid(grid), width);
    let cells = match rows {
        0 | 1 => SINGLE_ROW_HEIGHT,
        _ => CELL_HEIGHT * rows as u32,
    };
    TITLE_HEIGHT + legend + cells
}

/// Draws `grid`: title, legend row, then the cells row by row.
pub(super) fn draw_grid<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    grid: &Grid,
) -> DrawResult<DB::ErrorType> {
    let (width, _) = area.dim_in_pixel();
    let area = titled(area, &grid.title, "", 18)?;
    let entries = legend::entries_grid(grid);
    let (legend_area, cells) = area.split_vertically(legend::height(&entries, width));
    legend::draw(&legend_area, &entries)?;
    let (rows, columns) = grid_shape(grid.cells.len());
    if rows == 0 {
        let style = ("sans-serif", 14)
            .into_font()
            .color(&GREY)
            .pos(Pos::new(HPos::Center, VPos::Center));
        let (w, h) = cells.dim_in_pixel();
        cells.draw(&Text::new(
            "nothing to plot",
            (w as i32 / 2, h as i32 / 2),
            style,
        ))?;
        return Ok(());
    }
    for (cell, part) in grid
        .cells
        .iter()
        .zip(cells.split_evenly((rows, columns)).iter())
    {
        let mut cell = cell.clone();
        cell.legend = Legend::Hidden;
        draw_framed(part, &cell, CELL)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::grid_shape;

    #[test]
    fn grids_fit_their_plots_with_few_empty_cells() {
        assert_eq!(grid_shape(0), (0, 0));
        assert_eq!(grid_shape(1), (1, 1));
        assert_eq!(grid_shape(2), (1, 2));
        assert_eq!(grid_shape(3), (1, 3));
        assert_eq!(grid_shape(4), (2, 2));
        assert_eq!(grid_shape(6), (2, 3));
        assert_eq!(grid_shape(7), (2, 4));
        assert_eq!(grid_shape(8), (2, 4));
        assert_eq!(grid_shape(14), (4, 4));
        assert_eq!(grid_shape(16), (4, 4));
        assert_eq!(grid_shape(17), (5, 4));
        for n in 1..=40 {
            let (rows, columns) = grid_shape(n);
            assert!(rows * columns >= n, "{n}: {rows} x {columns}");
            assert!(
                columns <= 4 && rows * columns - n < columns,
                "{n}: {rows} x {columns}"
            );
        }
    }
}
