// The report page's script: draws the charts (vega-embed, SVG, Vega's expression interpreter
// so that the page needs no eval) and makes the evaluations table sortable, filterable and
// paged. window.halfcarReport exposes the views and the table to the page's tests.
(function () {
  "use strict";
  var data = JSON.parse(document.getElementById("halfcar-data").textContent);
  var report = (window.halfcarReport = { views: {}, charts: data.charts, table: null, errors: [] });

  var select = function () { return false; };
  if (data.table && document.getElementById("evaluations-table")) select = setUpTable(data.table);
  drawCharts();

  // ---- the evaluations table ---------------------------------------------------------
  function setUpTable(t) {
  var PAGE = 100;
  var columns = t.columns;
  var col = {};
  columns.forEach(function (c, i) { col[c.name] = i; });
  var state = { status: "", text: "", all: false, sort: null, descending: false, page: 0, selected: null };
  var shown = [];  // row indices after filtering and sorting

  function cellText(value) {
    if (value === null || value === undefined) return "NaN";
    return String(value);
  }
  function visibleColumns() {
    return columns.map(function (c, i) { return i; }).filter(function (i) { return state.all || columns[i].key; });
  }
  function refilter() {
    var vis = visibleColumns();
    var needle = state.text.trim().toLowerCase();
    shown = [];
    for (var r = 0; r < t.rows.length; ++r) {
      var row = t.rows[r];
      if (state.status && row[col.status] !== state.status) continue;
      if (needle) {
        var hit = false;
        for (var k = 0; k < vis.length && !hit; ++k) hit = cellText(row[vis[k]]).toLowerCase().indexOf(needle) >= 0;
        if (!hit) continue;
      }
      shown.push(r);
    }
    if (state.sort !== null) {
      var c = state.sort, numeric = columns[c].numeric, sign = state.descending ? -1 : 1;
      shown.sort(function (a, b) {
        var x = t.rows[a][c], y = t.rows[b][c];
        if (numeric) {
          var xn = x === null || typeof x !== "number", yn = y === null || typeof y !== "number";
          if (xn || yn) return xn === yn ? a - b : xn ? 1 : -1;  // NaN last
          return x === y ? a - b : (x < y ? -1 : 1) * sign;
        }
        x = cellText(x); y = cellText(y);
        return x === y ? a - b : (x < y ? -1 : 1) * sign;
      });
    }
  }
  function render() {
    var table = document.getElementById("evaluations-table");
    var vis = visibleColumns();
    var head = "<tr>";
    vis.forEach(function (i) {
      var c = columns[i];
      var cls = state.sort === i ? (state.descending ? "sorted-down" : "sorted-up") : "";
      var sub = c.label !== c.name ? "<br><small>" + escape(c.name) + "</small>" : "";
      head += '<th data-column="' + i + '" class="' + cls + '" title="' + escape(c.name) + '">' + escape(c.label) + sub + "</th>";
    });
    table.tHead.innerHTML = head + "</tr>";
    var pages = Math.max(1, Math.ceil(shown.length / PAGE));
    state.page = Math.min(state.page, pages - 1);
    var first = state.page * PAGE, last = Math.min(shown.length, first + PAGE);
    var body = [];
    for (var s = first; s < last; ++s) {
      var row = t.rows[shown[s]];
      var cls = row[col.status] === "failed" ? "failed" : "";
      if (state.selected !== null && row[col.evaluation] === state.selected) cls += " selected";
      var tr = '<tr class="' + cls + '" data-evaluation="' + row[col.evaluation] + '">';
      for (var k = 0; k < vis.length; ++k) {
        var v = row[vis[k]];
        tr += columns[vis[k]].numeric ? (v === null ? '<td class="nan">NaN</td>' : "<td>" + cellText(v) + "</td>")
                                       : '<td class="text">' + escape(cellText(v)) + "</td>";
      }
      body.push(tr + "</tr>");
    }
    table.tBodies[0].innerHTML = body.join("");
    document.getElementById("table-count").textContent =
      (shown.length ? "rows " + (first + 1) + "–" + last + " of " + shown.length : "no rows") +
      (shown.length !== t.rows.length ? " (filtered from " + t.rows.length + ")" : "") +
      ", page " + (state.page + 1) + " of " + pages;
    document.getElementById("page-prev").disabled = state.page === 0;
    document.getElementById("page-next").disabled = state.page >= pages - 1;
  }
  function escape(text) {
    return String(text).replace(/[&<>"']/g, function (c) {
      return { "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;", "'": "&#39;" }[c];
    });
  }
  function update() { refilter(); render(); }
  // Selects the row of `evaluation`: clears the filters that hide it, turns to its page.
  function selectRow(evaluation) {
    state.selected = evaluation;
    refilter();
    var at = shown.findIndex(function (r) { return t.rows[r][col.evaluation] === evaluation; });
    if (at < 0) {
      state.status = ""; state.text = "";
      document.getElementById("status-filter").value = "";
      document.getElementById("text-filter").value = "";
      refilter();
      at = shown.findIndex(function (r) { return t.rows[r][col.evaluation] === evaluation; });
    }
    if (at >= 0) state.page = Math.floor(at / PAGE);
    render();
    var tr = document.querySelector('#evaluations-table tr.selected');
    if (tr) tr.scrollIntoView({ block: "center" });
    return at >= 0;
  }
  report.table = {
    data: t,
    select: selectRow,
    shownRows: function () { return shown.slice(); },
    setStatus: function (s) { state.status = s; state.page = 0; update(); },
  };
  document.getElementById("status-filter").addEventListener("change", function (e) { state.status = e.target.value; state.page = 0; update(); });
  document.getElementById("text-filter").addEventListener("input", function (e) { state.text = e.target.value; state.page = 0; update(); });
  document.getElementById("all-columns").addEventListener("change", function (e) { state.all = e.target.checked; update(); });
  document.getElementById("page-prev").addEventListener("click", function () { state.page--; render(); });
  document.getElementById("page-next").addEventListener("click", function () { state.page++; render(); });
  document.querySelector("#evaluations-table thead").addEventListener("click", function (e) {
    var th = e.target.closest("th");
    if (!th) return;
    var c = Number(th.dataset.column);
    if (state.sort === c) state.descending = !state.descending; else { state.sort = c; state.descending = false; }
    update();
  });
  document.querySelectorAll("a.goto").forEach(function (a) {
    a.addEventListener("click", function () { selectRow(Number(a.dataset.evaluation)); });
  });
  document.querySelectorAll("button.toggle-more").forEach(function (b) {
    b.addEventListener("click", function () {
      var table = b.parentElement.querySelector("table.compare");
      table.classList.toggle("all");
      b.textContent = table.classList.contains("all") ? "the study's metrics only" : "every output";
    });
  });
  update();
  return selectRow;
  }

  // ---- the charts -----------------------------------------------------------------------
  function drawCharts() {
  var options = { actions: false, renderer: "svg", ast: true, expr: vegaEmbed.expressionInterpreter,
                  tooltip: { theme: "light" } };
  var done = data.charts.map(function (chart) {
    var el = document.querySelector("#" + chart.id + " .view");
    return vegaEmbed(el, chart.spec, options).then(function (result) {
      report.views[chart.id] = result.view;
      var meta = (chart.spec.usermeta || {}).halfcar || {};
      if (meta.select) {
        result.view.addEventListener("click", function (event, item) {
          if (item && item.datum && typeof item.datum.evaluation === "number") select(item.datum.evaluation);
        });
      }
    }).catch(function (error) {
      report.errors.push(chart.id + ": " + error);
      el.textContent = "This chart could not be drawn: " + error;
      console.error(error);
    });
  });
  report.ready = Promise.all(done).then(function () { document.body.setAttribute("data-ready", "true"); });
  }
})();
