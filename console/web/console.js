// The console page: reads the API (docs/console.md), follows /api/events, sends commands.
// No framework, no build step. A token in the page's address (?token=...) is sent with
// every request.
"use strict";
const token = new URLSearchParams(location.search).get("token");
const $ = (id) => document.getElementById(id);
let machines = [], jobs = [], selected = null, detail = null, layerShown = null, follow = true;

function headers() {
  const h = { "X-Operator": $("who").value.trim() || "operator" };
  if (token) h["Authorization"] = "Bearer " + token;
  return h;
}
function withToken(url) { return token ? url + (url.includes("?") ? "&" : "?") + "token=" + encodeURIComponent(token) : url; }
async function api(path, opts = {}) {
  const r = await fetch(path, Object.assign({ headers: headers() }, opts));
  const body = await r.json().catch(() => ({}));
  if (!r.ok) throw new Error(body.error || ("HTTP " + r.status));
  return body;
}
function hms(s) {
  if (s === null || s === undefined) return "–";
  s = Math.round(s);
  const h = Math.floor(s / 3600), m = Math.floor(s / 60) % 60, ss = s % 60;
  return `${h}:${String(m).padStart(2, "0")}:${String(ss).padStart(2, "0")}`;
}
function el(tag, attrs = {}, ...kids) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === "class") e.className = v; else if (k.startsWith("on")) e.addEventListener(k.slice(2), v);
    else e.setAttribute(k, v);
  }
  for (const k of kids) e.append(k);
  return e;
}

// --- machines -------------------------------------------------------------------------
function renderMachines() {
  const box = $("machines");
  box.replaceChildren(...machines.map((m) => el("div", { class: "card", "data-machine": m.id },
    el("h3", {}, m.name),
    el("p", {}, `${m.uri} · ${m.variable ? "variable" : "fixed"} thickness ${m.thickness_mm[0]}–${m.thickness_mm[1]} mm`),
    m.identity ? el("p", {}, `reports protocol ${m.identity.protocol}, envelope ${m.identity.envelope_mm.join(" × ")} mm`) : "",
    el("p", { class: "machine-state" }, "state: ", el("strong", {}, m.state), m.fault ? ` — fault: ${m.fault}` : ""),
    el("p", {}, m.job ? `job #${m.job.id} ${m.job.name}: ${m.job.layer} of ${m.job.layers} layers built (${m.job.state})` : "no job"),
    el("p", {}, m.queue.length ? `queue: ${m.queue.map((i) => "#" + i).join(", ")}` : "queue empty"))));
  const sel = $("machine"), keep = sel.value;
  if (sel.options.length !== machines.length) {
    sel.replaceChildren(...machines.map((m) => el("option", { value: m.id }, m.name)));
    if (keep) sel.value = keep;
  }
}

// --- jobs -----------------------------------------------------------------------------
const actions = {
  start: ["ready"], pause: ["building"], resume: ["paused", "failed"],
  cancel: ["slicing", "ready", "queued", "building", "paused"], dequeue: ["queued"],
};
const labels = { start: "Queue", pause: "Pause", resume: "Resume", cancel: "Cancel", dequeue: "Unqueue" };
function layersText(j) {
  if (j.state === "slicing") return `slicing ${Math.round(100 * j.slice_progress)} %`;
  return j.layers ? `${j.layers_built} / ${j.layers}` : "–";
}
function etaText(j) {
  if (j.eta_basis === "done") return "done";
  if (j.eta_s === null || j.eta_s === undefined) return "–";
  return `${hms(j.eta_s)} (${j.eta_basis === "measured" ? "measured" : "plan"})`;
}
function renderJobs() {
  const tb = $("jobs").querySelector("tbody");
  tb.replaceChildren(...jobs.slice().reverse().map((j) => {
    const acts = el("td", { class: "actions" });
    for (const a of Object.keys(actions))
      if (actions[a].includes(j.state)) acts.append(el("button", { type: "button", "data-action": a, "data-job": j.id,
        onclick: () => command(j.id, a) }, labels[a]));
    if (j.state === "queued" && j.queue_position > 0)
      acts.append(el("button", { type: "button", "data-action": "up", "aria-label": "move up in the queue",
        onclick: () => move(j.id, j.queue_position - 1) }, "▲"));
    acts.append(el("button", { type: "button", "data-action": "details", onclick: () => select(j.id) }, "Details"));
    const tr = el("tr", { "data-job": j.id, class: j.id === selected ? "selected" : "" },
      el("td", {}, String(j.id)), el("td", {}, j.name), el("td", {}, j.machine),
      el("td", { class: `state state-${j.state}` }, j.state + (j.held ? " (held at the machine)" : "")),
      el("td", { class: "layers" }, layersText(j)), el("td", {}, etaText(j)), acts);
    return tr;
  }));
}
async function command(id, what) {
  $("command-msg").textContent = "";
  try { await api(`/api/jobs/${id}/${what}`, { method: "POST" }); select(id); }
  catch (e) { $("command-msg").textContent = `job ${id}: ${e.message}`; }
  refresh();
}
async function move(id, to) {
  try { await api(`/api/jobs/${id}/move?to=${to}`, { method: "POST" }); } catch (e) { $("command-msg").textContent = e.message; }
  refresh();
}

// --- one job ----------------------------------------------------------------------------
function select(id) { selected = id; layerShown = null; follow = true; $("d-follow").setAttribute("aria-pressed", "true"); refresh(); }
function planRows(p) {
  const rows = [];
  const add = (k, v) => rows.push(el("dt", {}, k), el("dd", {}, v));
  if (!p || p.fits === undefined) { add("plan", "not yet"); return rows; }
  add("fits", p.fits ? "yes" : "no: " + (p.message || ""));
  add("reading", p.reading || "");
  if (p.fits) {
    add("layers", `${p.layers} (${p.mode}${p.resampled ? `, resampled from ${p.job_layers} job layers` : ""})`);
    if (p.thinner_layers) add("note", `${p.thinner_layers} job layers are thinner than the machine's and lose their detail`);
    add("build time", hms(p.build_time_s) + (p.timing_assumed ? " (assumed timing)" : " (profile's timing model)"));
    add("as uniform layers", `${p.uniform_layers} × ${p.uniform_thickness_mm} mm: ${hms(p.uniform_time_s)}`);
    add("saving", `${(100 * p.saving).toFixed(1)} % ${p.resampled ? "a variable machine would save" : "against uniform layers"}`);
  }
  return rows;
}
function renderDetail() {
  const d = detail, sec = $("detail");
  if (!d) { sec.hidden = true; return; }
  sec.hidden = false;
  $("detail-h").textContent = `Job #${d.id}: ${d.name} on ${d.machine} — ${d.state}`;
  $("d-progress").textContent = d.state === "slicing" ? `slicing: ${Math.round(100 * d.slice_progress)} %`
    : d.layers ? `layer ${Math.min(d.layers_built + (d.state === "building" ? 1 : 0), d.layers)} of ${d.layers}; ${d.layers_built} built` : (d.error || "");
  $("d-bar").value = d.state === "slicing" ? d.slice_progress : (d.layers ? d.layers_built / d.layers : 0);
  $("d-eta").textContent = d.eta_basis === "measured"
    ? `ETA ${hms(d.eta_s)}: the plan's time model × ${d.eta_factor.toFixed(3)}, measured over ${d.eta_layers_measured} layers`
    : d.eta_basis === "plan" ? `ETA ${hms(d.eta_s)}: the plan's time model (no layer measured yet)` : (d.eta_basis === "done" ? "done" : "");
  $("d-note").textContent = d.state === "failed" || d.state === "refused" ? d.error : (d.held || d.state === "paused" ? d.note : "");
  $("d-plan").replaceChildren(...planRows(d.plan));
  if (d.layers) {
    if (follow || layerShown === null) layerShown = Math.min(d.layers_built, d.layers - 1);
    layerShown = Math.max(0, Math.min(layerShown, d.layers - 1));
    const src = withToken(`/api/jobs/${d.id}/layers/${layerShown}.svg`);
    if ($("d-layer").getAttribute("src") !== src) $("d-layer").setAttribute("src", src);
    $("d-layer-k").textContent = `layer ${layerShown + 1} of ${d.layers}` + (layerShown === d.layers_built && d.state === "building" ? " (being built)" : "");
  }
  for (const c of ["error", "thickness"]) {
    const src = withToken(`/api/jobs/${d.id}/charts/${c}.svg?v=${d.state}`);
    if ($("d-" + c).getAttribute("src") !== src) $("d-" + c).setAttribute("src", src);
  }
  $("d-report").setAttribute("href", withToken(`/api/jobs/${d.id}/report.json`));
  $("history").replaceChildren(...d.events.map((e) => el("li", { "data-kind": e.kind },
    el("time", { datetime: e.time }, e.time.replace("T", " ").replace(/\..*/, "")), `${e.kind} — ${e.who}: ${e.text}`)));
}
$("d-prev").addEventListener("click", () => { follow = false; $("d-follow").setAttribute("aria-pressed", "false"); layerShown--; renderDetail(); });
$("d-next").addEventListener("click", () => { follow = false; $("d-follow").setAttribute("aria-pressed", "false"); layerShown++; renderDetail(); });
$("d-follow").addEventListener("click", () => { follow = true; $("d-follow").setAttribute("aria-pressed", "true"); renderDetail(); });

// --- upload -------------------------------------------------------------------------------
$("new-job").addEventListener("submit", async (ev) => {
  ev.preventDefault();
  $("upload-msg").textContent = "";
  const fd = new FormData($("new-job"));
  const name = ($("file").files[0] || {}).name || "";
  if (name.toLowerCase().endsWith(".cli")) for (const k of ["tol", "method", "min_layer", "max_layer", "build_dir"]) fd.delete(k);
  $("submit").disabled = true;
  try {
    const r = await api("/api/jobs", { method: "POST", body: fd });
    $("upload-msg").textContent = "";
    select(r.id);
  } catch (e) { $("upload-msg").textContent = e.message; }
  $("submit").disabled = false;
});

// --- staying current ----------------------------------------------------------------------
let pending = null;
async function refresh() {
  try {
    [machines, jobs] = await Promise.all([api("/api/machines"), api("/api/jobs")]);
    if (selected !== null) detail = await api(`/api/jobs/${selected}`);
    renderMachines(); renderJobs(); renderDetail();
  } catch (e) { $("link").textContent = "error: " + e.message; }
}
function soon() { if (!pending) pending = setTimeout(() => { pending = null; refresh(); }, 150); }
function listen() {
  const es = new EventSource(withToken("/api/events"));
  es.onopen = () => { $("link").textContent = "live"; soon(); };
  es.onmessage = soon;
  es.addEventListener("gap", soon);
  es.onerror = () => { $("link").textContent = "reconnecting…"; };
}
$("who").value = localStorage.getItem("cloudrp-who") || "";
$("who").addEventListener("change", () => localStorage.setItem("cloudrp-who", $("who").value.trim()));
document.addEventListener("keydown", (e) => {  // n: new job; Escape: close the job
  if (e.target.matches("input, select, textarea")) return;
  if (e.key === "n") { e.preventDefault(); $("file").focus(); }
  if (e.key === "Escape") { selected = null; detail = null; renderDetail(); }
});
refresh();
listen();
setInterval(refresh, 5000);
