// The study reports in a real browser: Debian's headless Chromium driven by puppeteer-core.
//
//   node report_browser_test.mjs --halfcar BIN --source ROOT --work DIR --screenshots DIR
//
// Rebuilds the report of every shipped study (a copy of results/<name>/ through `halfcar
// report`), runs a study whose designs partly fail, a Pareto study with a hand-made Monte Carlo
// verification (tests/report/fixtures), a folder of 10,000 evaluations and the fit, opens each
// report.html from file:// and asserts, against the folder's CSV files read here:
//   - no console error, no page error, no request but file:// ones;
//   - every chart rendered (an SVG of non-zero size) with as many marks as its data rows;
//   - hovering a point of the Pareto front shows that design's values (pareto.csv's row),
//     clicking it selects its row in the table;
//   - the table holds as many rows as evaluations.csv (or, sampled, says so);
//   - filtering it to `failed` shows exactly the failed rows, with their reasons;
//   - a sample of its cells equals evaluations.csv's;
//   - a verification shows its table and error bars.
// Saves a screenshot of each report into the screenshots directory. Prints "N passed, N failed".
import { execFileSync } from "node:child_process";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import puppeteer from "puppeteer-core";

const args = Object.fromEntries(
  process.argv.slice(2).reduce((pairs, a, i, all) => (a.startsWith("--") ? [...pairs, [a.slice(2), all[i + 1]]] : pairs), []));
const halfcar = args.halfcar;
const source = args.source;
const work = args.work;
const shots = args.screenshots;
const chromium = process.env.HALFCAR_CHROMIUM || "/usr/bin/chromium";
fs.rmSync(work, { recursive: true, force: true });
fs.mkdirSync(work, { recursive: true });
fs.mkdirSync(shots, { recursive: true });

let passed = 0, failed = 0;
function check(condition, what) {
  if (condition) { passed++; return true; }
  failed++;
  console.log("FAILED: " + what);
  return false;
}

// ---- the folders' files, read here (not by halfcar) --------------------------------------
function parseCsv(text) {
  const rows = [];
  let row = [], field = "", quoted = false;
  for (let i = 0; i < text.length; ++i) {
    const c = text[i];
    if (quoted) {
      if (c === '"') { if (text[i + 1] === '"') { field += '"'; ++i; } else quoted = false; }
      else field += c;
    } else if (c === '"' && field === "") quoted = true;
    else if (c === ",") { row.push(field); field = ""; }
    else if (c === "\n") { row.push(field.replace(/\r$/, "")); rows.push(row); row = []; field = ""; }
    else field += c;
  }
  if (field !== "" || row.length) { row.push(field); rows.push(row); }
  return { header: rows[0], rows: rows.slice(1).filter((r) => !(r.length === 1 && r[0] === "")) };
}
function readCsv(dir, stem) {
  const file = path.join(dir, stem + ".csv");
  return fs.existsSync(file) ? parseCsv(fs.readFileSync(file, "utf8")) : null;
}
const finite = (text) => text !== "" && Number.isFinite(Number(text));
function halfcarRun(...argv) {
  return execFileSync(halfcar, argv, { encoding: "utf8", stdio: ["ignore", "pipe", "pipe"] });
}
function copyFolder(from, to) {
  fs.mkdirSync(to, { recursive: true });
  for (const name of fs.readdirSync(from)) {
    if (name === "report.html" || name.startsWith("evaluations.sqlite")) continue;
    fs.copyFileSync(path.join(from, name), path.join(to, name));
  }
}

// The marks each chart must have, counted from the CSV file it draws.
function expectedMarks(dir, spec) {
  const meta = spec.usermeta.halfcar;
  const t = readCsv(dir, meta.source);
  const finiteCells = (columns) => t.rows.reduce((n, r) => n + columns.filter((c) => finite(r[c])).length, 0);
  const after = (n) => t.header.map((_, i) => i).filter((i) => i >= n);
  switch (meta.kind) {
    case "pareto": {
      const ev = readCsv(dir, "evaluations");
      const s = JSON.parse(fs.readFileSync(path.join(dir, "summary.json"), "utf8"));
      const objectives = s.study.study.objectives.map((o) => ev.header.indexOf(o.metric));
      const cloud = ev.rows.filter((r) => r[ev.header.indexOf("status")] === "ok" && objectives.every((c) => finite(r[c]))).length;
      const marks = { evaluations: cloud, front: t.rows.length, knee: readCsv(dir, "pareto_knee").rows.length };
      if (s.study.study.objectives.length === 2) marks.front_line = t.rows.length;
      const v = readCsv(dir, "verification");
      if (v) marks.verification = marks.verification_x_error = marks.verification_y_error = v.rows.length;
      return marks;
    }
    case "sweep": {
      const n = finiteCells(after(1));
      return { lines: n, points: n };
    }
    case "monte_carlo": {
      const n = t.rows.length * Math.floor((t.header.length - 1) / 4);
      return { equivalent_linear: n, band_limited_linear: n, monte_carlo: n, monte_carlo_error: n };
    }
    case "psd": return { psd: 2 * t.rows.length };
    case "convergence": return { convergence: finiteCells(after(1)) };
    case "optimum": {
      const c = t.header.indexOf(meta.column);
      const n = t.rows.filter((r) => finite(r[c])).length;
      return { lines: n, points: n };
    }
    default: return null;
  }
}

// The items of each named mark in a Vega view's scenegraph, in the page.
async function markCounts(page, id) {
  return page.evaluate((id) => {
    const counts = {};
    // A mark: {marktype, name, items}; a group mark's items hold marks of their own.
    (function walk(mark) {
      if (mark.marktype === "group") {
        for (const item of mark.items || []) for (const child of item.items || []) walk(child);
      } else if (mark.name) {
        const name = mark.name.replace(/_marks$/, "");
        counts[name] = (counts[name] || 0) + (mark.items || []).length;
      }
    })(window.halfcarReport.views[id].scenegraph().root);
    return counts;
  }, id);
}

const flags = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
               "--disable-background-networking", "--disable-component-update", "--disable-sync"];
const profile = fs.mkdtempSync(path.join(os.tmpdir(), "halfcar-chromium-"));
// protocolTimeout: a screenshot of the 10,000-row page on a loaded 2-core machine (the sanitizer
// pass) once took longer than puppeteer's default 180 s; the test's own limit is ctest's.
const browser = await puppeteer.launch({ executablePath: chromium, headless: true, args: flags, userDataDir: profile,
                                         defaultViewport: { width: 1280, height: 900 },
                                         protocolTimeout: 600000 });

async function openReport(name, dir) {
  const file = path.join(dir, "report.html");
  const page = await browser.newPage();
  const problems = [], requests = [];
  page.on("console", (m) => { if (m.type() === "error") problems.push("console: " + m.text()); });
  page.on("pageerror", (e) => problems.push("page error: " + e.message));
  page.on("request", (r) => { if (!r.url().startsWith("file://")) requests.push(r.url()); });
  page.on("requestfailed", (r) => { if (!r.url().startsWith("file://")) requests.push(r.url()); });
  await page.goto("file://" + file, { waitUntil: "load" });
  await page.waitForSelector("body[data-ready=true]", { timeout: 120000 });
  return { page, problems, requests, file };
}

async function checkReport(name, dir, { sampled = false, verification = false } = {}) {
  const { page, problems, requests, file } = await openReport(name, dir);
  const charts = await page.evaluate(() => window.halfcarReport.charts.map((c) => ({ id: c.id, spec: c.spec })));
  const errors = await page.evaluate(() => window.halfcarReport.errors);
  check(errors.length === 0, `${name}: charts drawn without error (${errors.join("; ")})`);

  // Every chart rendered, with as many marks as data rows.
  for (const chart of charts) {
    const box = await page.evaluate((id) => {
      const svg = document.querySelector("#" + id + " svg");
      if (!svg) return null;
      const r = svg.getBoundingClientRect();
      return { width: r.width, height: r.height };
    }, chart.id);
    check(box && box.width > 100 && box.height > 100, `${name} ${chart.spec.name}: an SVG is drawn (${JSON.stringify(box)})`);
    const expected = expectedMarks(dir, chart.spec);
    if (!check(expected !== null, `${name} ${chart.spec.name}: a known kind of chart`)) continue;
    const counts = await markCounts(page, chart.id);
    for (const [mark, n] of Object.entries(expected)) {
      check(counts[mark] === n, `${name} ${chart.spec.name}: ${n} ${mark} marks as data rows (drawn ${counts[mark]})`);
    }
  }

  // The table against evaluations.csv.
  const ev = readCsv(dir, "evaluations");
  const status = ev.header.indexOf("status"), reason = ev.header.indexOf("reason");
  const byEvaluation = new Map(ev.rows.map((r) => [Number(r[0]), r]));
  const table = await page.evaluate(() => ({ rows: window.halfcarReport.table.data.rows.length,
                                             total: window.halfcarReport.table.data.total,
                                             sampled: window.halfcarReport.table.data.sampled,
                                             note: document.getElementById("table-note").textContent,
                                             dom: document.querySelectorAll("#evaluations-table tbody tr").length }));
  check(table.total === ev.rows.length, `${name}: the table counts ${ev.rows.length} evaluations (${table.total})`);
  if (sampled) {
    check(table.sampled && table.rows < ev.rows.length && /Sampled/.test(table.note),
          `${name}: the table holds a sample (${table.rows} of ${ev.rows.length}) and says so`);
  } else {
    check(!table.sampled && table.rows === ev.rows.length, `${name}: the table holds every row (${table.rows} of ${ev.rows.length})`);
  }
  check(table.dom === Math.min(100, table.rows), `${name}: the first page shows ${Math.min(100, table.rows)} rows (${table.dom})`);

  // Filtered to `failed`: the failed rows, with their reasons.
  await page.select("#status-filter", "failed");
  const failedRows = ev.rows.filter((r) => r[status] === "failed");
  const shownFailed = await page.evaluate(() => {
    const t = window.halfcarReport.table;
    const c = t.data.columns.findIndex((x) => x.name === "evaluation");
    return t.shownRows().map((i) => t.data.rows[i][c]);
  });
  check(shownFailed.length === failedRows.length && shownFailed.every((e, i) => e === Number(failedRows[i][0])),
        `${name}: filtered to failed, the table shows the ${failedRows.length} failed rows (${shownFailed.length})`);
  const domFailed = await page.evaluate(() => [...document.querySelectorAll("#evaluations-table tbody tr")].map((tr) => ({
    failed: tr.classList.contains("failed"), evaluation: Number(tr.dataset.evaluation),
    reason: [...tr.children][[...document.querySelectorAll("#evaluations-table thead th")].findIndex((th) => th.title === "reason")].textContent })));
  check(domFailed.length === Math.min(100, failedRows.length) &&
        domFailed.every((r) => r.failed && r.reason === byEvaluation.get(r.evaluation)[reason]),
        `${name}: the failed rows shown carry their reasons from evaluations.csv`);
  await page.select("#status-filter", "");

  // A sample of cells, every column shown, against evaluations.csv.
  await page.click("#all-columns");
  const inTable = await page.evaluate(() => window.halfcarReport.table.data.rows.map((r) => r[0]));
  const picks = [inTable[0], inTable[inTable.length - 1]];
  for (let k = 0; k < 6; ++k) picks.push(inTable[Math.floor(((k + 1) * 7919) % inTable.length)]);
  let cells = 0, equal = 0;
  for (const evaluation of picks) {
    const shown = await page.evaluate((e) => {
      window.halfcarReport.table.select(e);
      const tr = document.querySelector("#evaluations-table tr.selected");
      const heads = [...document.querySelectorAll("#evaluations-table thead th")].map((th) => th.title);
      return tr ? { heads, cells: [...tr.children].map((td) => td.textContent) } : null;
    }, evaluation);
    if (!check(shown !== null, `${name}: evaluation ${evaluation} can be selected`)) continue;
    const csvRow = byEvaluation.get(evaluation);
    shown.heads.forEach((head, i) => {
      const c = ev.header.indexOf(head);
      const want = csvRow[c], got = shown.cells[i];
      cells++;
      if (finite(want) || want === "NaN") equal += (want === "NaN" ? got === "NaN" : Number(got) === Number(want)) ? 1 : 0;
      else equal += got === want ? 1 : 0;
    });
  }
  check(cells > 0 && equal === cells, `${name}: ${cells} sampled cells equal evaluations.csv (${equal} equal)`);
  await page.click("#all-columns");

  // The Pareto front: hover a point for its values, click it to select its evaluation.
  const pareto = charts.find((c) => c.spec.usermeta.halfcar.kind === "pareto");
  if (pareto) {
    const front = readCsv(dir, "pareto");
    const i = Math.floor(front.rows.length / 2);
    await page.evaluate((id) => document.getElementById(id).scrollIntoView({ block: "center" }), pareto.id);
    const points = await page.$$(`#${pareto.id} g.front_marks path`);
    if (check(points.length === front.rows.length, `${name}: ${front.rows.length} front points to hover (${points.length})`)) {
      await points[i].hover();
      await page.waitForSelector("#vg-tooltip-element.visible", { timeout: 10000 });
      const tip = await page.evaluate(() => [...document.querySelectorAll("#vg-tooltip-element tr")].map((tr) =>
        [tr.querySelector(".key").textContent, tr.querySelector(".value").textContent]));
      const values = tip.filter(([key]) => key !== "evaluation").map(([, v]) => Number(v));
      const want = front.rows[i].map(Number);
      const close = values.length === want.length && values.every((v, k) => Math.abs(v - want[k]) <= 1e-5 * Math.abs(want[k]));
      check(close, `${name}: hovering front point ${i} shows pareto.csv row ${i} (${JSON.stringify(values)} against ${JSON.stringify(want)})`);
      const evaluation = Number((tip.find(([key]) => key === "evaluation") || [])[1]);
      await points[i].click();
      const selected = await page.evaluate(() => {
        const tr = document.querySelector("#evaluations-table tr.selected");
        return tr ? Number(tr.dataset.evaluation) : null;
      });
      const row = byEvaluation.get(selected);
      const same = row && front.header.slice(0, 4).every((p) => row[ev.header.indexOf(p)] === front.rows[i][front.header.indexOf(p)]);
      check(selected === evaluation && same, `${name}: clicking it selects evaluation ${evaluation}, the design of pareto.csv row ${i} (${selected})`);
    }
  }

  if (verification) {
    const v = readCsv(dir, "verification");
    const rows = await page.evaluate(() => document.querySelectorAll("#verification-table tbody tr").length);
    check(rows === v.rows.length, `${name}: the verification table shows ${v.rows.length} designs (${rows})`);
  }

  // The top of the page (study, chosen design, first chart), and the first chart alone, as
  // the page opens (the checks above have filtered and selected rows).
  await page.reload({ waitUntil: "load" });
  await page.waitForSelector("body[data-ready=true]", { timeout: 120000 });
  await page.setViewport({ width: 1280, height: 1700 });
  await page.evaluate(() => window.scrollTo(0, 0));
  await page.screenshot({ path: path.join(shots, `report_${name}.png`), fullPage: false });
  await page.setViewport({ width: 1280, height: 900 });
  if (charts.length) {
    await page.evaluate((id) => window.scrollTo(0, document.getElementById(id).getBoundingClientRect().top + window.scrollY - 60),
                        charts[0].id);
    await page.screenshot({ path: path.join(shots, `report_${name}_chart.png`), fullPage: false });
  }
  check(problems.length === 0, `${name}: no console or page error (${problems.join("; ")})`);
  check(requests.length === 0, `${name}: no request beyond file:// (${requests.join(", ")})`);
  const size = fs.statSync(file).size;
  console.log(`${name}: report.html ${size} bytes, ${charts.length} charts, ${table.rows} table rows`);
  await page.close();
  return size;
}

// ---- the folders ----------------------------------------------------------------------
try {
  const results = path.join(source, "results");
  for (const name of fs.readdirSync(results).sort()) {
    const from = path.join(results, name);
    if (!fs.existsSync(path.join(from, "summary.json"))) continue;
    const dir = path.join(work, name);
    copyFolder(from, dir);
    halfcarRun("report", dir);
    // The report samples a table whose evaluations.csv exceeds kReportTableBytes
    // (src/study/study_folder.h, 3 MB) and says so.
    const sampled = fs.statSync(path.join(from, "evaluations.csv")).size > 3e6;
    await checkReport(name, dir, { sampled });
  }

  // A study whose designs partly fail (a linearization limited to 2 iterations).
  const failing = path.join(work, "failing_designs");
  halfcarRun("run", path.join(source, "tests/report/browser/failing_designs.json"), "--out", failing, "--quiet", "--no-plots");
  const failedCount = readCsv(failing, "evaluations").rows.filter((r) => r.includes("failed")).length;
  check(failedCount > 0, `failing_designs: the study has failed rows (${failedCount})`);
  await checkReport("failing_designs", failing);

  // The hand-made verification of three designs of the shipped Pareto study.
  const verified = path.join(work, "verified_pareto");
  copyFolder(path.join(results, "comfort_vs_road_holding"), verified);
  fs.copyFileSync(path.join(source, "tests/report/fixtures/verification.csv"), path.join(verified, "verification.csv"));
  const summary = JSON.parse(fs.readFileSync(path.join(verified, "summary.json"), "utf8"));
  summary.verification = JSON.parse(fs.readFileSync(path.join(source, "tests/report/fixtures/verification.json"), "utf8"));
  fs.writeFileSync(path.join(verified, "summary.json"), JSON.stringify(summary, null, 2));
  halfcarRun("report", verified);
  await checkReport("verified_pareto", verified, { verification: true });

  // 10,000 evaluations: the shipped iso study's rows repeated, every 97th failed.
  const big = path.join(work, "ten_thousand");
  copyFolder(path.join(results, "iso_comfort_vs_road_holding"), big);
  const ev = readCsv(big, "evaluations");
  const st = ev.header.indexOf("status"), re = ev.header.indexOf("reason");
  const lines = [ev.header.join(",")];
  for (let i = 0; i < 10000; ++i) {
    const row = ev.rows[i % ev.rows.length].slice();
    row[0] = String(i);
    if (i % 97 === 5) {
      for (let c = 1 + 4; c < st; ++c) row[c] = "NaN";
      row[st] = "failed";
      row[re] = '"the linearization did not converge in 2 iterations, residual 0.1"';
    }
    lines.push(row.join(","));
  }
  fs.writeFileSync(path.join(big, "evaluations.csv"), lines.join("\n") + "\n");
  halfcarRun("report", big);
  const bigSize = await checkReport("ten_thousand", big, { sampled: true });
  check(bigSize <= 5e6, `ten_thousand: report.html of 10,000 evaluations within 5 MB (${bigSize} bytes)`);

  // The fit's report.
  const fit = path.join(work, "fit");
  fs.mkdirSync(fit, { recursive: true });
  halfcarRun("fit", path.join(source, "studies/fit_example.json"), "-o", path.join(fit, "fit.json"), "--no-plots");
  {
    const { page, problems, requests } = await openReport("fit", fit);
    const charts = await page.evaluate(() => window.halfcarReport.charts.map((c) => c.id));
    const loops = JSON.parse(fs.readFileSync(path.join(fit, "fit.json"), "utf8")).loops;
    check(charts.length === loops.length, `fit: one chart per loop (${charts.length} of ${loops.length})`);
    for (let l = 0; l < charts.length; ++l) {
      const counts = await markCounts(page, charts[l]);
      const samples = parseCsv(fs.readFileSync(path.resolve(path.join(source, "studies"), loops[l].file), "utf8")).rows.length;
      check(counts.measured === samples && counts.fitted === samples,
            `fit: loop ${l + 1} draws its ${samples} samples measured and fitted (${counts.measured}, ${counts.fitted})`);
    }
    await page.screenshot({ path: path.join(shots, "report_fit.png"), fullPage: false });
    check(problems.length === 0, `fit: no console or page error (${problems.join("; ")})`);
    check(requests.length === 0, `fit: no request beyond file:// (${requests.join(", ")})`);
    await page.close();
  }
} catch (error) {
  check(false, "the test ran to its end: " + (error.stack || error));
} finally {
  await browser.close();
  fs.rmSync(profile, { recursive: true, force: true });
}
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed === 0 ? 0 : 1);
