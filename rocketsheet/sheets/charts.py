"""Native charts: the paper's pictures, drawn by the spreadsheet from the live cells.

Each chart gets whole-number axis ticks, the body font and a size that fits one printed page;
the builder anchors it in an area of its own (its own print range), so no page holds a strip
of a chart.
"""

from __future__ import annotations

from openpyxl.chart import BarChart, Reference, ScatterChart, Series
from openpyxl.chart.error_bar import ErrorBars
from openpyxl.chart.data_source import NumDataSource, NumRef
from openpyxl.chart.shapes import GraphicalProperties
from openpyxl.chart.text import RichText
from openpyxl.drawing.line import LineProperties
from openpyxl.drawing.text import CharacterProperties, Font as DrawingFont, Paragraph, \
    ParagraphProperties

from .style import FONT_NAME

#: chart size, cm: two stacked fit a landscape page
WIDTH_CM, HEIGHT_CM = 16.0, 8.0


def _text(size_pt: float = 10.0, bold: bool = False) -> RichText:
    cp = CharacterProperties(latin=DrawingFont(typeface=FONT_NAME), sz=int(size_pt * 100),
                             b=bold)
    return RichText(p=[Paragraph(pPr=ParagraphProperties(defRPr=cp), endParaRPr=cp)])


def _title(text: str, size_pt: float):
    """A chart or axis title in the body font family."""
    from openpyxl.chart.text import Text
    from openpyxl.chart.title import Title
    from openpyxl.drawing.text import RegularTextRun
    cp = CharacterProperties(latin=DrawingFont(typeface=FONT_NAME), sz=int(size_pt * 100),
                             b=True)
    para = Paragraph(pPr=ParagraphProperties(defRPr=cp), r=[RegularTextRun(rPr=cp, t=text)])
    return Title(tx=Text(rich=RichText(p=[para])), overlay=False)


def _finish(chart, title: str, x_title: str, y_title: str, x_format: str = "0",
            y_format: str = "0"):
    chart.title = _title(title, 12)
    if x_title:
        chart.x_axis.title = _title(x_title, 10)
    chart.y_axis.title = _title(y_title, 10)
    chart.x_axis.number_format = x_format
    chart.y_axis.number_format = y_format
    for axis in (chart.x_axis, chart.y_axis):
        axis.delete = False
        axis.txPr = _text(10)
        axis.numFmt.sourceLinked = False
    chart.height, chart.width = HEIGHT_CM, WIDTH_CM
    return chart


def time_chart(ws, x_col: int, y_col: int, header_row: int, first_row: int, last_row: int,
               title: str, y_title: str):
    """A line of one table column against time (Figures 27, 28 and 32)."""
    chart = ScatterChart()
    chart.style = 13
    chart.legend = None
    xs = Reference(ws, min_col=x_col, min_row=first_row, max_row=last_row)
    ys = Reference(ws, min_col=y_col, min_row=header_row, max_row=last_row)
    series = Series(ys, xs, title_from_data=True)
    series.marker.symbol = "none"
    series.smooth = False
    series.graphicalProperties.line.width = 22000
    chart.series.append(series)
    return _finish(chart, title, "Time (sec)", y_title)


def apogee_bars(ws, label_col: int, value_col: int, sd_col: int, first_row: int,
                last_row: int, title: str):
    """The methods' apogees and the field mean as bars; the field mean with its ± SD as an
    error bar (``sd_col`` holds 0 for the methods and the SD for the field mean)."""
    chart = BarChart()
    chart.type = "bar"
    chart.style = 10
    chart.legend = None
    data = Reference(ws, min_col=value_col, min_row=first_row, max_row=last_row)
    cats = Reference(ws, min_col=label_col, min_row=first_row, max_row=last_row)
    chart.add_data(data, titles_from_data=False)
    chart.set_categories(cats)
    sd = Reference(ws, min_col=sd_col, min_row=first_row, max_row=last_row)
    bars = ErrorBars(errBarType="both", errValType="cust", noEndCap=False,
                     plus=NumDataSource(numRef=NumRef(f=str(sd))),
                     minus=NumDataSource(numRef=NumRef(f=str(sd))),
                     spPr=GraphicalProperties(ln=LineProperties(w=19050, solidFill="000000")))
    chart.series[0].errBars = bars
    chart.series[0].graphicalProperties.solidFill = "5B9BD5"
    chart.y_axis.scaling.min = 0
    chart.gapWidth = 60
    return _finish(chart, title, "", "Apogee (m)")


def dots(ws, x_col: int, y_col: int, first_row: int, last_row: int, title: str,
         size: int) -> Series:
    """Points (x, y) of two columns as dark-blue dots, with no line between them."""
    xs = Reference(ws, min_col=x_col, min_row=first_row, max_row=last_row)
    ys = Reference(ws, min_col=y_col, min_row=first_row, max_row=last_row)
    s = Series(ys, xs, title=title)
    s.marker.symbol = "circle"
    s.marker.size = size
    s.marker.graphicalProperties = GraphicalProperties(solidFill="1F4E79")
    s.marker.graphicalProperties.line.solidFill = "1F4E79"
    s.graphicalProperties.line.noFill = True
    return s


def dot_plot(ws, x_col: int, y_col: int, first_row: int, last_row: int,
             marks: list[tuple[str, int, int, int]], title: str):
    """Each measured apogee as a dot at (apogee, launch number), and each method's apogee as
    a vertical line: ``marks`` holds (name, x column, y column, first row) of two-point
    series (the same x twice, y from 0 to the number of launches)."""
    chart = ScatterChart()
    chart.style = 13
    chart.series.append(dots(ws, x_col, y_col, first_row, last_row, "Measured (Table 1)", 6))
    colours = ("C00000", "00B050", "7030A0", "ED7D31", "000000")
    for i, (name, mx, my, mrow) in enumerate(marks):
        s = Series(Reference(ws, min_col=my, min_row=mrow, max_row=mrow + 1),
                   Reference(ws, min_col=mx, min_row=mrow, max_row=mrow + 1), title=name)
        s.marker.symbol = "none"
        s.graphicalProperties.line.solidFill = colours[i % len(colours)]
        s.graphicalProperties.line.width = 22000
        if i == len(marks) - 1:
            s.graphicalProperties.line.dashStyle = "dash"
        chart.series.append(s)
    chart.legend.position = "r"
    chart.legend.txPr = _text(10)
    chart.y_axis.majorUnit = 5
    return _finish(chart, title, "Apogee (m)", "Launch sequence")
