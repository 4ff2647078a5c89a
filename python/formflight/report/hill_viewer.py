"""An interactive 3D view of the deputy's path in the chief's Hill frame, drawn on a canvas
by a few lines of script in the page: one scale for all three axes (a 50 m PCO beside a
1000 m ATO keeps its true shape), drag to turn, wheel to zoom, a box per phase to show or
hide it, the view refitted to what is shown. No library, so the report stays small and
opens offline."""

from __future__ import annotations

import json

import numpy as np

# Points per phase kept for the view (evenly spaced in time).
MAX_POINTS_PER_PHASE = 1200
PALETTE = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
           "#bcbd22", "#17becf"]

_SCRIPT = """
<script>
(function () {
  var data = JSON.parse(document.getElementById('hill3d-data').textContent);
  var cv = document.getElementById('hill3d'), ctx = cv.getContext('2d');
  var az = -0.9, el = 0.45, zoom = 1.0, drawn = 0;
  var shown = data.phases.map(function () { return true; });
  function bounds() {
    var lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
    data.phases.forEach(function (p, k) {
      if (!shown[k]) return;
      p.pts.forEach(function (q) { for (var i = 0; i < 3; i++) { lo[i] = Math.min(lo[i], q[i]); hi[i] = Math.max(hi[i], q[i]); } });
    });
    if (!isFinite(lo[0])) { lo = [-1, -1, -1]; hi = [1, 1, 1]; }
    var c = [0, 1, 2].map(function (i) { return 0.5 * (lo[i] + hi[i]); });
    var r = Math.max(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 1e-3) * 0.5;
    return {c: c, r: r};
  }
  function niceStep(r) {
    var raw = r / 2, p = Math.pow(10, Math.floor(Math.log10(raw))), f = raw / p;
    return (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * p;
  }
  function project(q, b, s) {
    // Hill x radial, y along-track, z orbit normal; z drawn up.
    var x = q[0] - b.c[0], y = q[1] - b.c[1], z = q[2] - b.c[2];
    var ca = Math.cos(az), sa = Math.sin(az), ce = Math.cos(el), se = Math.sin(el);
    var u = ca * x - sa * y, w = sa * x + ca * y;
    return [cv.width / 2 + s * u, cv.height / 2 - s * (ce * z - se * w)];
  }
  function draw() {
    var b = bounds(), s = zoom * 0.46 * Math.min(cv.width, cv.height) / (b.r * Math.sqrt(3));
    ctx.clearRect(0, 0, cv.width, cv.height);
    ctx.font = '12px sans-serif';
    var st = niceStep(b.r), names = data.axes;
    for (var i = 0; i < 3; i++) {
      var a = b.c.slice(), e = b.c.slice();
      for (var j = 0; j < 3; j++) { if (j !== i) { a[j] -= b.r; e[j] -= b.r; } }
      a[i] -= b.r; e[i] += b.r;
      var pa = project(a, b, s), pe = project(e, b, s);
      ctx.strokeStyle = '#888'; ctx.lineWidth = 1; ctx.beginPath(); ctx.moveTo(pa[0], pa[1]); ctx.lineTo(pe[0], pe[1]); ctx.stroke();
      ctx.fillStyle = '#333';
      for (var v = Math.ceil(a[i] / st) * st; v <= e[i] + 1e-9; v += st) {
        var q = a.slice(); q[i] = v; var pq = project(q, b, s);
        ctx.fillRect(pq[0] - 1.5, pq[1] - 1.5, 3, 3); ctx.fillText(String(+v.toPrecision(4)), pq[0] + 3, pq[1] + 12);
      }
      ctx.font = 'bold 12px sans-serif'; ctx.fillText(names[i], pe[0] + 6, pe[1]); ctx.font = '12px sans-serif';
    }
    drawn = 0;
    data.phases.forEach(function (p, k) {
      if (!shown[k] || p.pts.length === 0) return;
      ctx.strokeStyle = p.color; ctx.lineWidth = 1.2; ctx.beginPath();
      p.pts.forEach(function (q, n) { var pq = project(q, b, s); if (n) ctx.lineTo(pq[0], pq[1]); else ctx.moveTo(pq[0], pq[1]); });
      ctx.stroke(); drawn += p.pts.length;
    });
    var o = project([0, 0, 0], b, s);
    ctx.fillStyle = '#000'; ctx.beginPath(); ctx.arc(o[0], o[1], 3, 0, 2 * Math.PI); ctx.fill(); ctx.fillText('chief', o[0] + 5, o[1] - 5);
    ctx.fillStyle = '#555'; ctx.fillText('one scale on all axes; tick spacing ' + st.toPrecision(3) + ' m', 8, cv.height - 8);
    window.__hill3d = {points_drawn: drawn, phases_shown: shown.filter(Boolean).length};
  }
  var box = document.getElementById('hill3d-phases');
  data.phases.forEach(function (p, k) {
    var lab = document.createElement('label'), cb = document.createElement('input');
    cb.type = 'checkbox'; cb.checked = true; cb.onchange = function () { shown[k] = cb.checked; draw(); };
    var only = document.createElement('button'); only.textContent = 'only'; only.type = 'button';
    only.onclick = function () { shown = shown.map(function (_, i) { return i === k; });
      box.querySelectorAll('input').forEach(function (c, i) { c.checked = shown[i]; }); draw(); };
    lab.style.color = p.color; lab.appendChild(cb); lab.appendChild(document.createTextNode(' ' + p.name + ' '));
    box.appendChild(lab); box.appendChild(only); box.appendChild(document.createTextNode('  '));
  });
  var drag = null;
  cv.onmousedown = function (ev) { drag = [ev.clientX, ev.clientY]; };
  window.addEventListener('mouseup', function () { drag = null; });
  cv.onmousemove = function (ev) {
    if (!drag) return;
    az += 0.01 * (ev.clientX - drag[0]); el = Math.max(-1.55, Math.min(1.55, el + 0.01 * (ev.clientY - drag[1])));
    drag = [ev.clientX, ev.clientY]; draw();
  };
  cv.onwheel = function (ev) { ev.preventDefault(); zoom *= ev.deltaY < 0 ? 1.15 : 1 / 1.15; draw(); };
  draw();
})();
</script>
"""


def script_json(obj, allow_nan: bool = False) -> str:
    r"""JSON to place inside a <script> element (its text is not HTML-decoded, so only a
    closing tag has to be kept out).

    Parameters
    ----------
    obj : object
        What to write; an object JSON does not know is written as its ``str``.
    allow_nan : bool
        Write NaN and infinities as ``NaN`` and ``Infinity`` (not strict JSON); when False
        they raise ValueError.

    Returns
    -------
    str
        The JSON text, every ``</`` written ``<\/``.

    Examples
    --------
    >>> from formflight.report.hill_viewer import script_json
    >>> print(script_json({"name": "</script>", "n": 2}))
    {"name": "<\/script>", "n": 2}
    """
    return json.dumps(obj, allow_nan=allow_nan, default=str).replace("</", "<\\/")


def viewer_html(history: dict, phases: list[dict], max_points: int = MAX_POINTS_PER_PHASE) -> str:
    """The canvas, its phase boxes and its data (positions rounded to the millimetre).

    Parameters
    ----------
    history : dict of str to numpy.ndarray
        The run's time history, columns of shape (N,): ``t_s`` [s],
        ``rel_pos_hill_{x,y,z}_m`` (the deputy relative to the chief, Hill frame) [m] and,
        when present, ``phase_row`` (each record's summary row; all are row 0 without it).
    phases : list of dict
        The summary's phase rows; row k's ``"name"`` labels its box, and its records are
        drawn in the k-th palette colour. A phase with no record is left out.
    max_points : int
        Points kept per phase, evenly spaced over its records.

    Returns
    -------
    str
        HTML: the phase boxes, a 1000 x 620 canvas, the data as a JSON script element and the
        script that draws it.
    """
    rows = np.asarray(history.get("phase_row", np.zeros(len(history["t_s"]))), dtype=float).astype(int)
    pos = np.column_stack([history[f"rel_pos_hill_{a}_m"] for a in "xyz"])
    out = []
    for k, p in enumerate(phases):
        idx = np.flatnonzero(rows == k)
        if idx.size == 0:
            continue
        idx = idx[np.unique(np.linspace(0, idx.size - 1, min(max_points, idx.size)).astype(int))]
        out.append({"name": p["name"], "color": PALETTE[k % len(PALETTE)],
                    "pts": np.round(pos[idx], 3).tolist()})
    data = {"axes": ["x radial [m]", "y along-track [m]", "z orbit normal [m]"], "phases": out}
    return ("<div id='hill3d-phases' class='controls'></div>"
            "<canvas id='hill3d' width='1000' height='620'></canvas>"
            f"<script type='application/json' id='hill3d-data'>{script_json(data)}</script>"
            + _SCRIPT)
