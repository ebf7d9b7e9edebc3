// choreo studio: the page only draws; every action is a call to the JSON API.
"use strict";

const LEFT = "#0072b2", RIGHT = "#d55e00", CENTRE = "#404040"; // the render crate's sides
const $ = (id) => document.getElementById(id);
// The player's camera as the page opens (and as "reset view" puts it back).
const VIEW_AT_START = { yaw: -0.6, pitch: 0.3, zoom: 1 };

const state = {
  overview: null,
  piece: null,        // the loaded piece (PieceAnswer)
  pieces: new Map(),  // id -> PieceAnswer, every piece loaded so far
  result: null,       // the present variation or sequence answer
  resultKind: null,   // "variation" | "shuffle"
  smoothed: null,     // SmoothAnswer of the present result
  tween: null,        // TweenAnswer
  cards: [],          // [{piece, move}]
  time: 0, playing: false, lastTick: null,
  ...VIEW_AT_START,
  highlight: null,    // [startFrame, endFrame) of the run pointed at
};

// What playing costs, read by the browser test and docs/benchmarks.md: animation frames
// drawn while playing, the clip frames they showed, frames of the clip passed over between
// two draws (none when the display is at least as fast as the clip), and the drawing time.
const playback = { ticks: 0, seconds: 0, shown: 0, skipped: 0, drawMs: 0, maxDrawMs: 0, maxGapMs: 0, lastFrame: null };
window.choreoPlayback = playback;
window.choreoStudio = state; // read by the browser test

// ---- the API ----

let busy = 0;
function setBusy(delta) {
  busy += delta;
  document.body.dataset.busy = String(busy);
  $("status").textContent = busy > 0 ? "working..." : "ready";
}

async function api(method, path, body) {
  setBusy(1);
  try {
    const response = await fetch(path, {
      method,
      headers: body ? { "Content-Type": "application/json" } : {},
      body: body ? JSON.stringify(body) : undefined,
    });
    const answer = await response.json();
    if (!response.ok) throw new Error(answer.error || response.statusText);
    clearError();
    return answer;
  } finally {
    setBusy(-1);
  }
}

function showError(error) {
  const box = $("error");
  box.textContent = "choreo: error: " + (error && error.message ? error.message : String(error));
  box.hidden = false;
}
function clearError() { $("error").hidden = true; $("error").textContent = ""; }

// Runs `work` now, or once more after the call in flight (settings regenerate as they change).
function coalesced(work) {
  let running = false, again = false;
  return async function run() {
    if (running) { again = true; return; }
    running = true;
    try { await work(); } catch (error) { showError(error); }
    running = false;
    if (again) { again = false; run(); }
  };
}

// ---- pieces ----

function pieceKey(p) { return p.root + "/" + p.path; }

// The corpus's pieces (by root/path) and the uploads (by id), in both piece menus.
function fillPieceSelects() {
  const listed = state.overview.pieces.map((p) => {
    const root = state.overview.roots[p.root];
    return `<option value="${escapeHtml(pieceKey(p))}">${escapeHtml(p.path || root)}</option>`;
  });
  const uploaded = [...state.pieces.values()].filter((p) => p.id.startsWith("upload:")).map((p) =>
    `<option value="${escapeHtml(p.id)}">uploaded: ${escapeHtml(p.command_path)}</option>`);
  const options = listed.concat(uploaded).join("");
  for (const [id, first] of [["piece-select", ""], ["palette-piece", `<option value="">(a piece)</option>`]]) {
    const select = $(id), keep = select.value;
    select.innerHTML = first + options;
    if ([...select.options].some((o) => o.value === keep)) select.value = keep;
  }
}

function fillLoadedSelects() {
  const options = [...state.pieces.values()].map((p) =>
    `<option value="${escapeHtml(p.id)}">${escapeHtml(p.name)}</option>`).join("");
  for (const id of ["tween-from-piece", "tween-to-piece"]) {
    const select = $(id), keep = select.value;
    select.innerHTML = options;
    if ([...select.options].some((o) => o.value === keep)) select.value = keep;
    else if (state.piece) select.value = state.piece.id;
  }
}

async function loadListed(key) {
  if (state.pieces.has(key)) return state.pieces.get(key); // an upload
  const [root, ...rest] = key.split("/");
  const piece = await api("POST", "/api/piece", { root: Number(root), path: rest.join("/") });
  state.pieces.set(piece.id, piece);
  fillLoadedSelects();
  return piece;
}

async function usePiece(piece) {
  state.piece = piece;
  state.result = null; state.smoothed = null; state.tween = null;
  clearResult();
  state.cards = sourceCards(piece);
  $("piece-name").textContent = `${piece.name}: ${piece.clip.frames} frames at ${piece.clip.fps.toFixed(1)} fps, ${piece.moves.length} moves`;
  $("tween-from-piece").value = piece.id;
  $("tween-to-piece").value = piece.id;
  $("tween-to-frame").value = Math.min(60, piece.clip.frames - 1);
  state.time = 0;
  renderCards();
  await regenerate();
}

async function uploadFiles(files) {
  const list = [...files];
  const motion = list.find((f) => /\.(bvh|amc)$/i.test(f.name));
  if (!motion) throw new Error("expected a .bvh file, or an .amc file with its .asf");
  const body = { name: motion.name, text: await motion.text() };
  if (/\.amc$/i.test(motion.name)) {
    const asf = list.find((f) => /\.asf$/i.test(f.name));
    if (asf) body.asf = await asf.text();
  }
  const piece = await api("POST", "/api/upload", body);
  state.pieces.set(piece.id, piece);
  fillLoadedSelects(); fillPieceSelects();
  if (!state.piece || !state.cards.length) { $("piece-select").value = piece.id; await usePiece(piece); return; }
  // A timeline is being made: keep it, and offer the upload's moves to add to it.
  $("palette-piece").value = piece.id;
  await showPalette(piece.id);
  $("status").textContent = `uploaded ${piece.name}: add its moves below, or choose it as the piece and Load`;
}

// ---- the variation ----

// Three numbers typed in a row of fields (an empty or non-numeric field is an error,
// not 0).
const TRIPLE_NAMES = { p: "parameters", r: "reference IC", i: "varied IC" };
function triple(prefix) {
  return [0, 1, 2].map((k) => {
    const text = $(prefix + k).value.trim();
    const value = text === "" ? NaN : Number(text);
    if (!Number.isFinite(value)) throw new Error(`${TRIPLE_NAMES[prefix]}: expected three numbers, found ${text === "" ? "an empty field" : JSON.stringify(text)}`);
    return value;
  });
}
function setTriple(prefix, values) { values.forEach((v, k) => { $(prefix + k).value = v; }); }

// The signed x offset: the sign menu times 10 to the slider's power (the value
// `choreo vary --offsets` takes; the default -1e-3 is Dabby's 0.999 against 1).
function offsetValue() { return Number($("offset-sign").value) * Math.pow(10, Number($("offset").value)); }

function showOffset() {
  $("offset-value").textContent = offsetValue().toExponential(2);
}

// The varied initial condition follows the slider: the reference's x plus the offset
// (its y and z as typed; `all` resets them to the reference's too).
function icFromOffset(all = false) {
  const ref = triple("r");
  const typed = (k) => { const text = $(`i${k}`).value.trim(); return all || text === "" ? ref[k] : Number(text); };
  setTriple("i", [+(ref[0] + offsetValue()).toPrecision(12), typed(1), typed(2)]);
}

// A varied x typed by hand moves the slider and its label to the offset it makes.
function offsetFromIc() {
  const d = triple("i")[0] - triple("r")[0];
  if (!Number.isFinite(d)) return;
  if (d === 0) { $("offset-value").textContent = "0"; return; }
  const slider = $("offset");
  $("offset-sign").value = d < 0 ? "-1" : "1";
  slider.value = Math.min(Number(slider.max), Math.max(Number(slider.min), Math.log10(Math.abs(d))));
  $("offset-value").textContent = d.toExponential(2);
}

function systemDefaults() {
  const info = state.overview.systems.find((s) => s.name === $("system").value);
  setTriple("p", info.params);
  setTriple("r", info.ref_ic);
  icFromOffset(true);
}

const regenerate = coalesced(async () => {
  if (!state.piece) return;
  const length = wholeField("length", 1, state.overview.limits.variation_units, "units (empty: as many as the source has)");
  const answer = await api("POST", "/api/vary", {
    piece: state.piece.id,
    system: $("system").value,
    params: triple("p"),
    ref_ic: triple("r"),
    ic: triple("i"),
    mapping: $("mapping").value,
    unit: $("unit").value,
    length,
    root: $("root").value,
  });
  state.result = answer; state.resultKind = "variation"; state.smoothed = null;
  const a = answer.analysis;
  $("analysis").textContent = `${a.units} units; opening ${a.opening} as the source, ${a.boundaries} boundaries, ` +
    `fraction kept (output positions that play the source's unit there) ${a.fraction_kept.toFixed(3)}, ${a.distinct_units} of ${a.source_units} units played, longest run ${a.longest_run}`;
  afterResult();
});

const playSequence = coalesced(async () => {
  if (!state.cards.length) return;
  const answer = await api("POST", "/api/shuffle", { cards: state.cards, root: $("root").value });
  state.result = answer; state.resultKind = "shuffle"; state.smoothed = null;
  $("analysis").textContent = `playing the hand-shuffled sequence: ${state.cards.length} cards, ${answer.boundaries.length} boundaries ` +
    `(a change here makes a variation of ${state.piece ? state.piece.name : "the piece"} again)`;
  afterResult();
});

// Cards for the moves `moves` (indices) of `piece`, in that order; all of its moves in
// its own order.
function cardsOf(piece, moves) { return moves.map((k) => ({ piece: piece.id, move: k })); }
function sourceCards(piece) { return cardsOf(piece, piece.moves.map((_, k) => k)); }

// The variation's order as cards: with move units each output position is one of the
// piece's moves (`FILE@move:K`), so the cards replay the variation (the same frames,
// the same floor rule) and can then be reordered by hand.
function variationAsCards() {
  if (state.resultKind !== "variation" || !state.result) throw new Error("make a variation first");
  const map = state.result.map;
  if (map.unit !== "move") throw new Error(`the variation's units are ${map.unit}: choose unit move to edit its order as cards`);
  const most = state.overview.limits.cards;
  if (map.chosen.length > most) throw new Error(`the variation has ${map.chosen.length} moves; the timeline holds at most ${most} cards`);
  state.cards = cardsOf(state.piece, map.chosen);
  renderCards();
  return playSequence();
}

function sourceAsCards() {
  if (!state.piece) throw new Error("choose a piece first");
  state.cards = sourceCards(state.piece);
  renderCards();
  return playSequence();
}

// No result (a piece just chosen, before its variation, or its variation refused): no
// panel may still show the previous piece's.
function clearResult() {
  document.body.dataset.result = "";
  $("cards-from-variation").disabled = true;
  $("analysis").textContent = ""; $("explain").textContent = "";
  renderMeasures(); renderReports(); renderExports();
  drawFigures(); drawTimeline(); drawStage();
}

function afterResult() {
  document.body.dataset.result = state.resultKind;
  $("cards-from-variation").disabled = !(state.resultKind === "variation" && state.result.map.unit === "move");
  renderMeasures(); renderReports(); renderExports(); renderCards();
  drawFigures(); drawTimeline(); drawStage();
}

// ---- smoothing and tweens ----

async function smoothNow() {
  if (!state.result) throw new Error("make a variation or a sequence first");
  const window = halfWindow();
  state.smoothed = await api("POST", "/api/smooth", {
    result: state.result.result, method: $("method").value, window, path_weight: pathWeight("path-weight"),
  });
  renderMeasures(); renderReports(); renderExports(); drawStage();
}

// The frames replaced on each side of a boundary (null when empty: grown until
// within the corpus p99), a whole number as `choreo smooth --window` takes.
function halfWindow() {
  const text = $("window").value.trim();
  if (text === "") return null;
  const frames = Number(text);
  if (!Number.isInteger(frames) || frames < 1) throw new Error(`window ${JSON.stringify(text)}: expected a whole number of frames, 1 or more (empty: grown until within p99)`);
  return frames;
}

// The path weight typed beside a method menu (null when empty: the method's own, shown
// as the placeholder). Only motion-graph has one; the field is off for the others.
function pathWeight(fieldId) {
  const field = $(fieldId);
  if (field.disabled || field.value === "") return null;
  const weight = Number(field.value);
  if (!(weight >= 0 && weight <= 1)) throw new Error("path weight: expected a number from 0 to 1");
  return weight;
}

function pathWeightFollowsMethod(methodId, fieldId) {
  const field = $(fieldId);
  field.placeholder = String(state.overview.path_weight_default);
  const follow = () => { field.disabled = $(methodId).value !== "motion-graph"; };
  $(methodId).addEventListener("change", follow);
  follow();
}

// A field's whole number within lo..=hi (null when empty), or an error that names the
// field and the range.
function wholeField(id, lo, hi, what) {
  const text = $(id).value.trim();
  if (text === "") return null;
  const n = Number(text);
  if (!Number.isInteger(n) || n < lo || n > hi) throw new Error(`${id} ${JSON.stringify(text)}: expected a whole number, ${lo} to ${hi} ${what}`);
  return n;
}

async function tweenNow() {
  const frames = wholeField("tween-frames", 1, state.overview.limits.frames_between, "frames between A and B (empty: chosen from the corpus)");
  const frameOfPiece = (end) => {
    const piece = state.pieces.get($(`tween-${end}-piece`).value);
    const last = piece && piece.clip ? piece.clip.frames - 1 : Number.MAX_SAFE_INTEGER;
    const frame = wholeField(`tween-${end}-frame`, 0, last, "(a frame of the piece, counted from 0)");
    if (frame == null) throw new Error(`tween-${end}-frame: expected a frame of the piece, counted from 0`);
    return frame;
  };
  state.tween = await api("POST", "/api/tween", {
    from: { piece: $("tween-from-piece").value, frame: frameOfPiece("from") },
    to: { piece: $("tween-to-piece").value, frame: frameOfPiece("to") },
    frames,
    method: $("tween-method").value,
    path_weight: pathWeight("tween-path-weight"),
  });
  $("explain").textContent = state.tween.explain;
  renderExports(); drawStage();
}

// ---- panels ----

function renderMeasures() {
  const m = (state.smoothed || state.result || {}).measures;
  if (!m) { $("measures").innerHTML = ""; return; }
  const after = m.largest_jump_after_deg;
  const mark = (v) => (v > m.corpus_p99_deg ? ' class="above"' : "");
  $("measures").innerHTML =
    `<tr><th>boundaries</th><td id="measure-boundaries">${m.boundaries}</td></tr>` +
    `<tr><th title="the largest change of a joint's rotation between two frames at a boundary">largest jump before (per frame)</th><td id="measure-before"${mark(m.largest_jump_before_deg)}>${m.largest_jump_before_deg.toFixed(2)}&deg;</td></tr>` +
    `<tr><th>largest jump after (per frame)</th><td id="measure-after"${after == null ? "" : mark(after)}>${after == null ? "not smoothed" : after.toFixed(2) + "&deg;"}</td></tr>` +
    `<tr><th>corpus p99 per frame</th><td>${m.corpus_p99_deg.toFixed(2)}&deg;</td></tr>` +
    `<tr><th>length</th><td>${m.frames} frames, ${m.duration_s.toFixed(2)} s</td></tr>`;
}

function renderReports() {
  const s = state.smoothed;
  // As `choreo smooth --map` prints it: every boundary accounted for, then each window.
  $("reports").textContent = s ? [s.summary.trimEnd()].concat(s.skeleton_note ? [s.skeleton_note] : []).join("\n") : "";
}

function renderExports() {
  const links = [];
  const r = state.result;
  const link = (id, result, kind, label) =>
    links.push(`<a id="${id}" href="/api/export/${encodeURIComponent(result)}/${kind}" download>${label}</a>`);
  if (r) {
    link("export-raw", r.result, "raw.bvh", "raw BVH");
    if (state.smoothed) link("export-smoothed", r.result, "smoothed.bvh", "smoothed BVH");
    link("export-map-json", r.result, "map.json", "map JSON");
    if (state.resultKind === "variation") {
      for (const f of ["map", "attractor"]) for (const ext of ["png", "svg"]) link(`export-${f}-${ext}`, r.result, `${f}.${ext}`, `${f} ${ext.toUpperCase()}`);
    }
    link("export-command", r.result, "command.txt", "command");
  }
  if (state.tween) link("export-tween", state.tween.result, "raw.bvh", "tween BVH");
  $("export-links").innerHTML = links.join(" ");
  const commands = [];
  if (state.smoothed) commands.push(state.smoothed.command); else if (r) commands.push(r.command);
  if (state.tween) commands.push(state.tween.command);
  $("command").textContent = commands.join("\n");
}

// ---- cards ----

function cardContinues(k) {
  if (k === 0) return true;
  const a = state.cards[k - 1], b = state.cards[k];
  return a.piece === b.piece && b.move === a.move + 1;
}

function renderCards() {
  const box = $("cards");
  box.innerHTML = "";
  const playing = playingCard();
  state.cards.forEach((card, k) => {
    const piece = state.pieces.get(card.piece);
    const range = piece.moves[card.move];
    const div = document.createElement("div");
    div.className = "card" + (cardContinues(k) ? "" : " boundary") + (k === playing ? " playing" : "");
    div.dataset.index = k;
    div.dataset.label = `${piece.name}@move:${card.move}`;
    div.innerHTML = `${escapeHtml(piece.name)} <b>${card.move}</b> <span class="quiet" title="the move's frames in its piece, counted from 0">frames ${range[0]}-${range[1]}</span>` +
      `<button data-act="dup" title="duplicate">+1</button><button data-act="del" title="delete">&times;</button>`;
    box.appendChild(div);
  });
}

function playingCard() {
  if (state.resultKind !== "shuffle" || !state.result) return -1;
  const frame = frameOf(state.result.clip);
  const starts = state.result.card_start_frames;
  let k = -1;
  for (let i = 0; i < starts.length; i++) if (starts[i] <= frame) k = i;
  return k;
}

function setupCards() {
  const box = $("cards");
  let drag = null;
  box.addEventListener("click", (event) => {
    const button = event.target.closest("button");
    if (!button) return;
    const k = Number(button.parentElement.dataset.index);
    if (button.dataset.act === "del") state.cards.splice(k, 1);
    else state.cards.splice(k + 1, 0, { ...state.cards[k] });
    renderCards(); playSequence();
  });
  box.addEventListener("pointerdown", (event) => {
    const card = event.target.closest(".card");
    if (!card || event.target.closest("button")) return;
    drag = { from: Number(card.dataset.index), element: card };
    card.classList.add("dragging");
    box.setPointerCapture(event.pointerId);
    event.preventDefault();
  });
  box.addEventListener("pointerup", (event) => {
    if (!drag) return;
    const to = dropIndex(event.clientX, event.clientY, drag.from);
    const from = drag.from;
    drag.element.classList.remove("dragging");
    drag = null;
    if (to === from) return;
    const [card] = state.cards.splice(from, 1);
    state.cards.splice(to, 0, card);
    renderCards(); playSequence();
  });
  box.addEventListener("pointercancel", () => { if (drag) drag.element.classList.remove("dragging"); drag = null; });
}

// The position a card dropped at (x, y) takes: before the first card whose centre is past it.
// Where card `from` goes when dropped at (x, y): before the first card whose left half
// (or row) the point is before, else at the end; counted once `from` is taken out.
function dropIndex(x, y, from) {
  const cards = [...$("cards").querySelectorAll(".card")];
  let before = cards.length;
  for (let k = 0; k < cards.length; k++) {
    const r = cards[k].getBoundingClientRect();
    const sameRow = y >= r.top && y <= r.bottom;
    if ((sameRow && x < r.left + r.width / 2) || y < r.top) { before = k; break; }
  }
  return before > from ? before - 1 : before;
}

async function showPalette(key) {
  if (!key) { $("palette").innerHTML = ""; return; }
  const piece = await loadListed(key);
  $("palette").innerHTML = piece.moves.map((m, k) =>
    `<button data-piece="${escapeHtml(piece.id)}" data-move="${k}">+ ${escapeHtml(piece.name)} ${k} <span class="quiet">(${m[1] - m[0]} fr)</span></button>`).join("");
}

// ---- the player ----

function shownClips() {
  const list = [];
  if (state.piece && $("show-source").checked) list.push({ label: "source", clip: state.piece.clip, alpha: 0.45 });
  if (state.result && $("show-raw").checked) list.push({ label: state.resultKind === "shuffle" ? "sequence (raw)" : "variation (raw)", clip: state.result.clip, alpha: 1 });
  if (state.smoothed && $("show-smoothed").checked) list.push({ label: "smoothed", clip: state.smoothed.clip, alpha: 1, wide: true });
  if (state.tween && $("show-tween").checked) list.push({ label: "tween", clip: state.tween.clip, alpha: 1 });
  return list;
}

function duration() {
  return Math.max(0.001, ...shownClips().map((c) => c.clip.frames / c.clip.fps));
}

function frameOf(clip) {
  let f = Math.floor(state.time * clip.fps + 1e-6);
  if ($("loop").checked) f %= clip.frames;
  return Math.max(0, Math.min(clip.frames - 1, f));
}

// Each clip's framing: the body's horizontal centre on every frame (the mean of its
// joints, averaged over a second around the frame so that a step does not shake the
// view), the floor height, the vertical middle, and the whole floor path's extent.
const framings = new WeakMap();
const FOLLOW_SECONDS = 1;
function framing(clip) {
  let f = framings.get(clip);
  if (f) return f;
  const p = clip.positions, n = clip.parents.length, frames = clip.frames;
  let minY = Infinity, maxY = -Infinity;
  const bounds = { x0: Infinity, x1: -Infinity, z0: Infinity, z1: -Infinity };
  // Prefix sums of each frame's centre, for the running mean.
  const sumX = new Float64Array(frames + 1), sumZ = new Float64Array(frames + 1);
  for (let t = 0; t < frames; t++) {
    let x = 0, z = 0;
    for (let j = 0; j < n; j++) {
      const i = (t * n + j) * 3;
      x += p[i]; z += p[i + 2];
      minY = Math.min(minY, p[i + 1]); maxY = Math.max(maxY, p[i + 1]);
      bounds.x0 = Math.min(bounds.x0, p[i]); bounds.x1 = Math.max(bounds.x1, p[i]);
      bounds.z0 = Math.min(bounds.z0, p[i + 2]); bounds.z1 = Math.max(bounds.z1, p[i + 2]);
    }
    sumX[t + 1] = sumX[t] + x / n; sumZ[t + 1] = sumZ[t] + z / n;
  }
  const half = Math.max(0, Math.round(FOLLOW_SECONDS * clip.fps / 2));
  const follow = new Float64Array(2 * frames);
  for (let t = 0; t < frames; t++) {
    const a = Math.max(0, t - half), b = Math.min(frames, t + half + 1);
    follow[2 * t] = (sumX[b] - sumX[a]) / (b - a); follow[2 * t + 1] = (sumZ[b] - sumZ[a]) / (b - a);
  }
  const size = Math.max(clip.body_size, 1e-6);
  // The whole floor: framed so that its wider side and a body's height both fit.
  const span = Math.max(bounds.x1 - bounds.x0, bounds.z1 - bounds.z0);
  f = {
    follow, floor: minY, cy: (minY + maxY) / 2, size,
    stage: {
      cx: (bounds.x0 + bounds.x1) / 2, cz: (bounds.z0 + bounds.z1) / 2,
      size: Math.max(size, 0.75 * span + 0.3 * size), floorHalf: Math.max(1.5 * size, span / 2 + size),
    },
  };
  framings.set(clip, f);
  return f;
}

// Where the camera looks on `frame` of the framed clip: following the dancer, or the
// whole floor the clip covers.
function camera(f, frame) {
  const common = { cy: f.cy, floor: f.floor, body: f.size };
  if ($("camera").value === "stage") return { ...common, cx: f.stage.cx, cz: f.stage.cz, size: f.stage.size, floorHalf: f.stage.floorHalf };
  const t = Math.max(0, Math.min(f.follow.length / 2 - 1, frame));
  return { ...common, cx: f.follow[2 * t], cz: f.follow[2 * t + 1], size: f.size, floorHalf: 1.5 * f.size };
}

function projector(view, pane) {
  const cy = Math.cos(state.yaw), sy = Math.sin(state.yaw), cp = Math.cos(state.pitch), sp = Math.sin(state.pitch);
  const distance = 2.2 * view.size / state.zoom, focal = Math.min(pane.w, pane.h) * 1.6;
  return (x, y, z) => {
    x -= view.cx; y -= view.cy; z -= view.cz;
    const x1 = cy * x + sy * z, z1 = -sy * x + cy * z;
    const y2 = cp * y - sp * z1, z2 = sp * y + cp * z1;
    const depth = distance - z2;
    const s = focal / Math.max(depth, 1e-6);
    return [pane.x + pane.w / 2 + x1 * s, pane.y + pane.h / 2 - y2 * s, depth];
  };
}

// The floor's grid, a quarter of a body's height apart (or twice, four times... that
// on a wide floor), fixed on the floor (not on the camera), so that a dancer
// travelling passes over its lines.
function drawFloor(g, view, project) {
  g.strokeStyle = "#ddd"; g.lineWidth = 1;
  const half = view.floorHalf;
  let step = view.body / 4;
  while (2 * half / step > 24) step *= 2;
  const x0 = Math.floor((view.cx - half) / step) * step, x1 = view.cx + half;
  const z0 = Math.floor((view.cz - half) / step) * step, z1 = view.cz + half;
  for (let x = x0; x <= x1 + 1e-9; x += step) line(g, project(x, view.floor, z0), project(x, view.floor, z1));
  for (let z = z0; z <= z1 + 1e-9; z += step) line(g, project(x0, view.floor, z), project(x1, view.floor, z));
}

function line(g, a, b) { g.beginPath(); g.moveTo(a[0], a[1]); g.lineTo(b[0], b[1]); g.stroke(); }

function drawFigure(g, clip, frame, project, alpha, wide) {
  const n = clip.parents.length, p = clip.positions, base = frame * n * 3;
  const at = (j) => project(p[base + 3 * j], p[base + 3 * j + 1], p[base + 3 * j + 2]);
  const points = []; for (let j = 0; j < n; j++) points.push(at(j));
  const colour = (j) => (clip.sides[j] === "L" ? LEFT : clip.sides[j] === "R" ? RIGHT : CENTRE);
  g.globalAlpha = alpha; g.lineCap = "round";
  const bones = [];
  for (let j = 0; j < n; j++) if (clip.parents[j] != null) bones.push(j);
  bones.sort((a, b) => points[b][2] - points[a][2]); // far to near
  for (const j of bones) {
    g.strokeStyle = colour(j); g.lineWidth = wide ? 4 : 3;
    line(g, points[clip.parents[j]], points[j]);
  }
  for (let j = 0; j < n; j++) {
    g.fillStyle = colour(j); g.beginPath(); g.arc(points[j][0], points[j][1], 2.5, 0, 2 * Math.PI); g.fill();
  }
  g.globalAlpha = 1;
  return {
    x0: Math.min(...points.map((q) => q[0])), x1: Math.max(...points.map((q) => q[0])),
    y0: Math.min(...points.map((q) => q[1])), y1: Math.max(...points.map((q) => q[1])),
  };
}

function drawStage() {
  const canvas = $("stage"), g = canvas.getContext("2d");
  g.clearRect(0, 0, canvas.width, canvas.height);
  const clips = shownClips();
  if (!clips.length) return;
  const overlay = $("layout").value === "overlay";
  const panes = overlay ? 1 : clips.length;
  const w = canvas.width / panes;
  // Which figures were drawn wholly inside their pane (read by the browser test).
  state.drawn = [];
  clips.forEach((c, k) => {
    const pane = { x: overlay ? 0 : k * w, y: 18, w, h: canvas.height - 18 };
    const framed = overlay ? clips[0].clip : c.clip;
    const view = camera(framing(framed), frameOf(framed));
    const project = projector(view, pane);
    g.save(); g.beginPath(); g.rect(pane.x, pane.y, pane.w, pane.h); g.clip();
    if (!overlay || k === 0) drawFloor(g, view, project);
    const frame = frameOf(c.clip);
    const box = drawFigure(g, c.clip, frame, project, overlay && k > 0 ? 0.85 : c.alpha, c.wide);
    g.restore();
    state.drawn.push({ label: c.label, frame, inside: box.x0 >= pane.x && box.x1 <= pane.x + pane.w && box.y0 >= pane.y && box.y1 <= pane.y + pane.h });
    g.fillStyle = "#333"; g.font = "13px sans-serif";
    const boundary = c.clip.boundaries.includes(frame) ? "  | boundary" : "";
    g.fillText(`${c.label}: frame ${frame}${boundary}`, overlay ? 8 : pane.x + 8, overlay ? 14 + 15 * k : 14);
  });
  const total = duration();
  $("scrub").value = Math.round(1000 * Math.min(state.time, total) / total);
  $("time").textContent = `${state.time.toFixed(2)} s / ${total.toFixed(2)} s`;
  if (state.resultKind === "shuffle") markPlayingCard();
  drawCursor();
}

function markPlayingCard() {
  const k = playingCard();
  document.querySelectorAll("#cards .card").forEach((el, i) => el.classList.toggle("playing", i === k));
}

function tick(now) {
  if (state.playing) {
    if (state.lastTick != null) {
      state.time += (now - state.lastTick) / 1000 * Number($("speed").value);
      const total = duration();
      if (state.time >= total) {
        if ($("loop").checked) state.time %= total;
        else { state.time = total; togglePlay(false); }
      }
    }
    state.lastTick = now;
    const began = performance.now();
    drawStage();
    countPlayback(performance.now() - began, now);
  }
  requestAnimationFrame(tick);
}

// One animation frame drawn while playing, against the first clip shown.
function countPlayback(drawMs, now) {
  const clips = shownClips();
  if (!clips.length) return;
  const frame = frameOf(clips[0].clip);
  if (playback.lastFrame != null && playback.lastNow != null) {
    playback.seconds += (now - playback.lastNow) / 1000;
    playback.maxGapMs = Math.max(playback.maxGapMs, now - playback.lastNow);
    const step = frame - playback.lastFrame;
    if (step > 1) playback.skipped += step - 1;
    if (step !== 0) playback.shown += 1;
  }
  playback.ticks += 1; playback.drawMs += drawMs; playback.maxDrawMs = Math.max(playback.maxDrawMs, drawMs);
  playback.lastFrame = frame; playback.lastNow = now; playback.fps = clips[0].clip.fps; playback.joints = clips[0].clip.parents.length;
}

function togglePlay(play) {
  state.playing = play ?? !state.playing;
  // Play at the end starts again from the beginning.
  if (state.playing && state.time >= duration()) state.time = 0;
  state.lastTick = null;
  playback.lastFrame = null; playback.lastNow = null;
  $("play").textContent = state.playing ? "Pause" : "Play";
}

function setupStage() {
  const canvas = $("stage");
  let orbit = null;
  canvas.addEventListener("pointerdown", (e) => { orbit = { x: e.clientX, y: e.clientY }; canvas.setPointerCapture(e.pointerId); });
  canvas.addEventListener("pointermove", (e) => {
    if (!orbit) return;
    state.yaw += (e.clientX - orbit.x) * 0.01;
    state.pitch = Math.max(-1.4, Math.min(1.4, state.pitch + (e.clientY - orbit.y) * 0.01));
    orbit = { x: e.clientX, y: e.clientY };
    drawStage();
  });
  canvas.addEventListener("pointerup", () => { orbit = null; });
  canvas.addEventListener("wheel", (e) => {
    e.preventDefault();
    state.zoom = Math.max(0.2, Math.min(8, state.zoom * Math.exp(-e.deltaY * 0.001)));
    drawStage();
  }, { passive: false });
  $("scrub").addEventListener("input", () => { state.time = Number($("scrub").value) / 1000 * duration(); drawStage(); });
  $("play").addEventListener("click", () => togglePlay());
  for (const id of ["layout", "camera", "show-source", "show-raw", "show-smoothed", "show-tween"]) $(id).addEventListener("change", drawStage);
}

// ---- timeline, map, attractor ----

function timelineClip() { return state.result ? state.result.clip : state.piece ? state.piece.clip : null; }

function drawTimeline() {
  const canvas = $("timeline"), g = canvas.getContext("2d");
  g.clearRect(0, 0, canvas.width, canvas.height);
  const clip = timelineClip();
  if (!clip) return;
  const x = (frame) => frame / clip.frames * canvas.width;
  g.fillStyle = "#eef"; g.fillRect(0, 8, canvas.width, 20);
  if (state.highlight) { g.fillStyle = "rgba(0,114,178,0.35)"; g.fillRect(x(state.highlight[0]), 4, Math.max(2, x(state.highlight[1]) - x(state.highlight[0])), 28); }
  g.fillStyle = "#d55e00";
  for (const b of clip.boundaries) g.fillRect(x(b) - 0.5, 6, 1.5, 24);
  drawCursor();
}

function drawCursor() {
  const canvas = $("timeline"), g = canvas.getContext("2d"), clip = timelineClip();
  if (!clip) return;
  // Redraw lightly: the cursor is a thin line at the present frame.
  const frame = frameOf(clip);
  const x = frame / clip.frames * canvas.width;
  if (drawCursor.last != null) {
    const lx = drawCursor.last;
    g.clearRect(lx - 2, 0, 4, 4); g.clearRect(lx - 2, 32, 4, 4);
  }
  g.fillStyle = "#000"; g.fillRect(x - 1, 0, 2, 4); g.fillRect(x - 1, 32, 2, 4);
  drawCursor.last = x;
  if (state.resultKind === "variation") drawAttractorMarker();
}

function runs(chosen) {
  const list = []; let start = 0;
  for (let i = 1; i <= chosen.length; i++) if (i === chosen.length || chosen[i] !== chosen[i - 1] + 1) { list.push([start, i]); start = i; }
  return list;
}

function runFrames(run) {
  const r = state.result, starts = r.unit_start_frames || r.card_start_frames;
  return [starts[run[0]], run[1] < starts.length ? starts[run[1]] : r.clip.frames];
}

function drawFigures() {
  drawMap(); drawAttractor();
}

function signature(values) {
  let h = 2166136261;
  for (const v of values) { h ^= v; h = Math.imul(h, 16777619) >>> 0; }
  return h.toString(16);
}

function drawMap() {
  const canvas = $("map"), g = canvas.getContext("2d");
  g.clearRect(0, 0, canvas.width, canvas.height);
  if (!state.result || !state.result.map) { canvas.dataset.signature = ""; return; }
  const map = state.result.map, chosen = map.chosen, units = map.units.length;
  canvas.dataset.signature = signature(chosen);
  canvas.dataset.boundaries = String(map.boundaries.length);
  const pad = 30, w = canvas.width - pad - 8, h = canvas.height - pad - 20;
  const px = (i) => pad + i / Math.max(1, chosen.length - 1) * w;
  const py = (u) => 12 + h - u / Math.max(1, units - 1) * h;
  g.strokeStyle = "#ccc"; g.strokeRect(pad, 12, w, h);
  g.fillStyle = "#555"; g.font = "11px sans-serif";
  g.fillText(`output position (${map.unit})`, pad, canvas.height - 4);
  const across = map.unit === "segment" ? "segment (by piece, then frames)" : "source unit";
  g.save(); g.translate(10, 12 + h); g.rotate(-Math.PI / 2); g.fillText(across, 0, 0); g.restore();
  runs(chosen).forEach((run, k) => {
    const hot = state.highlight && runFrames(run)[0] === state.highlight[0];
    g.strokeStyle = hot ? "#000" : ["#0072b2", "#009e73", "#cc79a7", "#e69f00"][k % 4];
    g.lineWidth = hot ? 3 : 1.5;
    g.beginPath(); g.moveTo(px(run[0]), py(chosen[run[0]]));
    g.lineTo(px(run[1] - 1), py(chosen[run[1] - 1])); g.stroke();
    g.fillStyle = g.strokeStyle;
    const dot = chosen.length > 200 ? 1 : 2.5;
    for (let i = run[0]; i < run[1]; i++) { g.beginPath(); g.arc(px(i), py(chosen[i]), hot ? dot + 1 : dot, 0, 2 * Math.PI); g.fill(); }
  });
  g.fillStyle = "#d55e00";
  g.fillText(`${map.boundaries.length} boundaries`, canvas.width - 90, 10);
}

let attractorProjection = null;
function drawAttractor() {
  const canvas = $("attractor"), g = canvas.getContext("2d");
  g.clearRect(0, 0, canvas.width, canvas.height);
  // A hand-shuffled sequence has a map but no attractor: only the map is shown.
  canvas.hidden = !!state.result && !state.result.attractor;
  if (!state.result || !state.result.attractor) { attractorProjection = null; return; }
  const a = state.result.attractor;
  const all = a.reference.concat(a.variation);
  let minX = Infinity, maxX = -Infinity, minZ = Infinity, maxZ = -Infinity;
  for (const p of all) { minX = Math.min(minX, p[0]); maxX = Math.max(maxX, p[0]); minZ = Math.min(minZ, p[2]); maxZ = Math.max(maxZ, p[2]); }
  const s = Math.min((canvas.width - 20) / (maxX - minX || 1), (canvas.height - 30) / (maxZ - minZ || 1));
  const project = (p) => [10 + (p[0] - minX) * s, canvas.height - 10 - (p[2] - minZ) * s];
  attractorProjection = project;
  // A line through the states, or dots where they were thinned too far apart to join
  // (the chords would cut across the attractor; the server says which).
  const path = (points, colour, joined) => {
    if (!joined) {
      g.fillStyle = colour;
      for (const p of points) { const q = project(p); g.fillRect(q[0] - 0.75, q[1] - 0.75, 1.5, 1.5); }
      return;
    }
    g.strokeStyle = colour; g.lineWidth = 1; g.beginPath();
    points.forEach((p, i) => { const q = project(p); if (i) g.lineTo(q[0], q[1]); else g.moveTo(q[0], q[1]); });
    g.stroke();
  };
  path(a.reference, "rgba(120,120,120,0.7)", a.joined[0]);
  path(a.variation, "rgba(230,120,0,0.8)", a.joined[1]);
  g.fillStyle = "#333"; g.font = "11px sans-serif";
  g.fillText(`${state.result.map.system}: reference (grey), variation (orange); x against z`, 10, 12);
  drawAttractorMarker();
}

function drawAttractorMarker() {
  if (!attractorProjection || !state.result || !state.result.attractor) return;
  const canvas = $("attractor"), g = canvas.getContext("2d");
  const starts = state.result.unit_start_frames, frame = frameOf(state.result.clip);
  let position = 0;
  for (let i = 0; i < starts.length; i++) if (starts[i] <= frame) position = i;
  const q = attractorProjection(state.result.attractor.samples[position]);
  if (drawAttractorMarker.last) {
    // Repaint the whole figure only when the marker moves far enough to matter.
    const [lx, ly] = drawAttractorMarker.last;
    if (Math.hypot(lx - q[0], ly - q[1]) < 1) return;
    drawAttractorMarker.last = null;
    drawAttractor();
    return;
  }
  g.fillStyle = "#000"; g.beginPath(); g.arc(q[0], q[1], 4, 0, 2 * Math.PI); g.fill();
  drawAttractorMarker.last = q;
}

function highlightRunAt(position) {
  const chosen = state.result.map.chosen;
  const run = runs(chosen).find((r) => position >= r[0] && position < r[1]);
  state.highlight = run ? runFrames(run) : null;
  drawTimeline(); drawMap();
}

function setupFigures() {
  const map = $("map");
  const positionAt = (e) => {
    const r = map.getBoundingClientRect(), pad = 30, w = map.width - pad - 8;
    const x = (e.clientX - r.left) * map.width / r.width;
    const n = state.result.map.chosen.length;
    return Math.max(0, Math.min(n - 1, Math.round((x - pad) / w * (n - 1))));
  };
  map.addEventListener("mousemove", (e) => { if (state.result && state.result.map) highlightRunAt(positionAt(e)); });
  map.addEventListener("click", (e) => {
    if (!state.result || !state.result.map) return;
    highlightRunAt(positionAt(e));
    if (state.highlight) { state.time = state.highlight[0] / state.result.clip.fps; drawStage(); }
  });
  const attractor = $("attractor");
  attractor.addEventListener("mousemove", (e) => {
    if (!attractorProjection) return;
    const r = attractor.getBoundingClientRect();
    const x = (e.clientX - r.left) * attractor.width / r.width, y = (e.clientY - r.top) * attractor.height / r.height;
    let best = 0, bestDistance = Infinity;
    state.result.attractor.samples.forEach((p, i) => {
      const q = attractorProjection(p), d = Math.hypot(q[0] - x, q[1] - y);
      if (d < bestDistance) { bestDistance = d; best = i; }
    });
    if (bestDistance < 12) highlightRunAt(best);
  });
  $("timeline").addEventListener("click", (e) => {
    const r = $("timeline").getBoundingClientRect(), clip = timelineClip();
    if (!clip) return;
    state.time = (e.clientX - r.left) / r.width * clip.frames / clip.fps;
    drawStage();
  });
}

// ---- start ----

function escapeHtml(text) {
  return String(text).replace(/[&<>"']/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;", "'": "&#39;" }[c]));
}

function guard(work) { return (...args) => Promise.resolve().then(() => work(...args)).catch(showError); }

async function start() {
  state.overview = await api("GET", "/api/overview");
  $("system").innerHTML = state.overview.systems.map((s) => `<option>${s.name}</option>`).join("");
  $("mapping").innerHTML = state.overview.mappings.map((m) => `<option>${m}</option>`).join("");
  const methods = state.overview.tween_methods.map((m) => `<option>${m}</option>`).join("");
  $("method").innerHTML = methods; $("tween-method").innerHTML = methods;
  pathWeightFollowsMethod("method", "path-weight"); pathWeightFollowsMethod("tween-method", "tween-path-weight");
  $("root").innerHTML = state.overview.root_paths.map((r) => `<option>${r}</option>`).join("");
  fillPieceSelects();
  systemDefaults(); showOffset();
  setupStage(); setupCards(); setupFigures();
  $("load-piece").addEventListener("click", guard(async () => usePiece(await loadListed($("piece-select").value))));
  // Cleared whatever the outcome, so that choosing the same (mended) file again uploads it.
  $("upload").addEventListener("change", guard(async (e) => {
    try { await uploadFiles(e.target.files); } finally { e.target.value = ""; }
  }));
  $("system").addEventListener("change", guard(() => { systemDefaults(); regenerate(); }));
  for (const [id, event] of [["offset", "input"], ["offset-sign", "change"]]) {
    $(id).addEventListener(event, guard(() => { showOffset(); icFromOffset(); regenerate(); }));
  }
  $("i0").addEventListener("input", offsetFromIc);
  for (const id of ["mapping", "unit", "length", "p0", "p1", "p2", "i0", "i1", "i2"]) $(id).addEventListener("change", () => regenerate());
  $("root").addEventListener("change", () => (state.resultKind === "shuffle" ? playSequence() : regenerate()));
  for (const id of ["r0", "r1", "r2"]) $(id).addEventListener("change", guard(() => { icFromOffset(); regenerate(); }));
  $("palette-piece").addEventListener("change", guard(() => showPalette($("palette-piece").value)));
  $("palette").addEventListener("click", (e) => {
    const button = e.target.closest("button");
    if (!button) return;
    state.cards.push({ piece: button.dataset.piece, move: Number(button.dataset.move) });
    renderCards(); playSequence();
  });
  $("smooth").addEventListener("click", guard(smoothNow));
  $("cards-from-variation").addEventListener("click", guard(variationAsCards));
  $("cards-from-source").addEventListener("click", guard(sourceAsCards));
  $("tween").addEventListener("click", guard(tweenNow));
  $("error").addEventListener("click", clearError);
  $("reset-view").addEventListener("click", () => { Object.assign(state, VIEW_AT_START); drawStage(); });
  $("tween-from-now").addEventListener("click", () => { if (state.piece) $("tween-from-frame").value = frameOf(state.piece.clip); });
  $("tween-to-now").addEventListener("click", () => { if (state.piece) $("tween-to-frame").value = frameOf(state.piece.clip); });
  requestAnimationFrame(tick);
  $("status").textContent = state.overview.pieces.length ? "ready: choose a piece and press Load" : "ready: upload a piece";
  // A link can name a piece, settings and a moment:
  // ?piece=0/NAME.bvh&unit=move&offset=-1&sign=plus&smooth=1&path_weight=1&camera=stage&t=2.5
  // (offset: the power of ten of the x offset's size; sign: minus, the default, or plus;
  // t: seconds)
  const query = new URLSearchParams(location.search);
  // A menu's value from the address, or an error naming it and what the menu offers.
  const choose = (id, value) => {
    const offered = [...$(id).options].map((o) => o.value);
    if (!offered.includes(value)) throw new Error(`${id}=${JSON.stringify(value)} in the page's address: expected one of ${offered.join(", ")}`);
    $(id).value = value;
  };
  if (query.get("unit")) choose("unit", query.get("unit"));
  if (query.get("path_weight")) { $("path-weight").value = query.get("path_weight"); $("tween-path-weight").value = query.get("path_weight"); }
  if (query.get("sign") === "plus") $("offset-sign").value = "1";
  if (query.get("offset") || query.get("sign")) {
    const offset = query.get("offset");
    if (offset) {
      const slider = $("offset"), exponent = Number(offset);
      if (!Number.isFinite(exponent) || exponent < Number(slider.min) || exponent > Number(slider.max)) {
        throw new Error(`offset=${JSON.stringify(offset)} in the page's address: expected the offset's power of ten, ${slider.min} to ${slider.max}`);
      }
      slider.value = offset;
    }
    showOffset(); icFromOffset();
  }
  if (["follow", "stage"].includes(query.get("camera"))) $("camera").value = query.get("camera");
  if (query.get("piece")) {
    $("piece-select").value = query.get("piece");
    await usePiece(await loadListed(query.get("piece")));
    if (query.get("smooth")) await smoothNow();
    const moment = Number(query.get("t"));
    if (Number.isFinite(moment) && moment > 0) { state.time = Math.min(moment, duration()); drawStage(); }
  }
}

start().catch(showError);
