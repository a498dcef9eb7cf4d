"""A row-cursor table whose Home/End (and ctrl+Home/End) jump to the first/last row, as in htop and k9s."""

from __future__ import annotations

from textual.binding import Binding
from textual.widgets import DataTable


class RowTable(DataTable):
    """The base of the UI's tables: a row cursor, zebra stripes, Home/End to the first/last row."""

    BINDINGS = [
        Binding("home,ctrl+home", "edge(False)", "first row", show=False),
        Binding("end,ctrl+end", "edge(True)", "last row", show=False),
    ]

    def on_mount(self) -> None:
        self.cursor_type = "row"
        self.zebra_stripes = True

    def action_edge(self, last: bool) -> None:
        """Put the cursor on the first (or the ``last``) row, scrolled into view."""
        if self.row_count:
            self.move_cursor(row=self.row_count - 1 if last else 0, scroll=True)
