/* The replay viewer: draws one frame (show line) of a parsed game log on a canvas and plays
 * the game.  Everything drawn is also published in window.viewerState (field metres and
 * degrees as in the log), and window.viewer is the page's API (load, seek, play, ...), which
 * the controls and keys use and tests drive. */
(function () {
  "use strict";

  const { parse, STATE, N } = window.RcgLog;

  const SPEEDS = [0.25, 0.5, 1, 2, 4, 8, 16];
  const STOPPED = /^(goal_|offside_|foul_|back_pass_|free_kick_fault_|catch_fault_|illegal_defense_|first_half_over|time_over|drop_ball|before_kick_off|pause|human_judge)/;

  const $ = (id) => document.getElementById(id);
  const canvas = $("field");
  const pitch = window.Pitch.createPitch(canvas);
  const COLORS = window.Pitch.COLORS;
  const marks = $("marks");

  let game = null;
  let frame = 0;
  let playing = false;
  let speed = 1;
  let acc = 0;
  let last = 0;
  let selected = -1;
  const options = { cones: false, trail: true };
  let messageItems = [];
  let messagesShown = -1;

  window.viewerState = { ready: false, error: null, loading: false };
  const FOLLOW_MS = 1000;
  let following = false;  // a live game, fetched again and again

  // --- loading -------------------------------------------------------------------------------

  function showError(text) {
    $("error").textContent = text;
    $("error").title = text;
    if (!game) $("drop").classList.add("shown");
    window.viewerState = { ...window.viewerState, ready: Boolean(game), error: text, loading: false };
  }

  // live: a refreshed game keeps the frame shown, or stays at the end if it was there
  function load(text, name, live = false) {
    let g;
    try {
      g = parse(text, name);
    } catch (exc) {
      if (!live) showError(exc.message);  // a live game may have no frame yet
      return false;
    }
    const atEnd = !game || frame >= game.frames - 1;
    const keep = live && game;
    game = g;
    pitch.setGoalWidth(Number(g.serverParams.goal_width) || 14.02);
    if (live) {
      frame = atEnd ? g.frames - 1 : Math.min(frame, g.frames - 1);
    } else {
      frame = 0;
      pause();
    }
    if (!keep) selected = -1;
    $("error").textContent = "";
    $("drop").classList.remove("shown");
    $("file-name").textContent = name;
    $("file-name").title = name;
    document.title = `${name} · mpades replay`;
    const seek = $("seek");
    seek.max = String(g.frames - 1);
    $("goto").min = String(g.time[0]);
    $("goto").max = String(g.time[g.frames - 1]);
    buildMessages();
    drawMarks();
    window.viewerState.error = null;
    draw();
    return true;
  }

  async function loadBytes(buffer, name) {
    let bytes = new Uint8Array(buffer);
    try {
      if (bytes[0] === 0x1f && bytes[1] === 0x8b) {
        const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream("gzip"));
        bytes = new Uint8Array(await new Response(stream).arrayBuffer());
      }
    } catch (exc) {
      showError(`${name}: corrupt gzip data (${exc.message})`);
      return false;
    }
    return load(new TextDecoder("utf-8").decode(bytes), name);
  }

  async function loadUrl(url) {
    const name = decodeURIComponent(url.split("/").pop() || url);
    window.viewerState.loading = true;
    try {
      const response = await fetch(url, { cache: "no-store" });
      if (!response.ok) throw new Error(`HTTP ${response.status} ${response.statusText}`);
      return await loadBytes(await response.arrayBuffer(), name);
    } catch (exc) {
      showError(`${name}: cannot fetch: ${exc.message}`);
      return false;
    } finally {
      window.viewerState.loading = false;
    }
  }

  // A live game (mpades soccer view --live): fetched again every second while the page is open.
  async function followUrl(url) {
    const name = decodeURIComponent(url.split("/").pop() || url);
    following = true;
    window.viewerState.following = true;
    for (;;) {
      try {
        const response = await fetch(url, { cache: "no-store" });
        if (response.ok) load(await response.text(), name, true);
      } catch (exc) {
        // the viewer's server is gone: keep what is shown
      }
      await new Promise((resolve) => setTimeout(resolve, FOLLOW_MS));
    }
  }

  async function loadFile(file) {
    window.viewerState.loading = true;
    try {
      return await loadBytes(await file.arrayBuffer(), file.name);
    } finally {
      window.viewerState.loading = false;
    }
  }

  // --- time ----------------------------------------------------------------------------------

  function seekFrame(i) {
    if (!game) return;
    frame = Math.max(0, Math.min(game.frames - 1, Math.round(i)));
    draw();
  }

  /* The first frame at or after cycle c (stoppages repeat a cycle; this is the first of them). */
  function frameOfCycle(c) {
    let lo = 0, hi = game.frames - 1;
    if (c > game.time[hi]) return hi;
    while (lo < hi) {
      const mid = (lo + hi) >> 1;
      if (game.time[mid] < c) lo = mid + 1; else hi = mid;
    }
    return lo;
  }

  function seekCycle(c) { if (game) seekFrame(frameOfCycle(c)); }
  function step(d) { pause(); seekFrame(frame + d); }
  function stepCycles(d) { if (game) { pause(); seekFrame(frameOfCycle(game.time[frame] + d)); } }

  function play() {
    if (!game) return;
    if (frame >= game.frames - 1) frame = 0;
    playing = true;
    acc = 0;
    last = performance.now();
    requestAnimationFrame(tick);
    draw();
  }
  function pause() {
    const was = playing;
    playing = false;
    if (was && game) draw();
  }
  function toggle() { if (playing) pause(); else play(); }

  function setSpeed(s) {
    speed = Number(s) || 1;
    $("speed").value = String(speed);
    if (game) draw();
  }
  function faster(d) {
    let k = SPEEDS.indexOf(speed);
    if (k < 0) k = 2;
    setSpeed(SPEEDS[Math.max(0, Math.min(SPEEDS.length - 1, k + d))]);
  }

  function tick(now) {
    if (!playing || !game) return;
    acc += (now - last) * speed;
    last = now;
    const period = Number(game.serverParams.simulator_step) || 100;
    if (acc >= period) {
      const n = Math.floor(acc / period);
      acc -= n * period;
      frame = Math.min(game.frames - 1, frame + n);
      if (frame >= game.frames - 1) playing = false;
      draw();
    }
    if (playing) requestAnimationFrame(tick);
  }

  function playerAt(k, j) {
    const g = game, at = k * N + j;
    return {
      side: j < 11 ? "l" : "r", unum: (j % 11) + 1, x: g.x[at], y: g.y[at], vx: g.vx[at], vy: g.vy[at],
      body: g.body[at], neck: g.neck[at], state: g.state[at], type: g.type[at],
      enabled: g.state[at] !== 0, goalie: (g.state[at] & STATE.GOALIE) !== 0,
      viewQuality: g.viewQuality[at] ? "h" : "l", viewWidth: g.viewWidth[at],
      stamina: g.stamina[at], effort: g.effort[at], recovery: g.recovery[at],
      capacity: Number.isNaN(g.capacity[at]) ? null : g.capacity[at],
      pointX: g.pointX[at], pointY: g.pointY[at],
    };
  }

  function draw() {
    if (!game) { pitch.render(null); return; }
    const players = [];
    for (let j = 0; j < N; j++) players.push(playerAt(frame, j));
    pitch.render(game, frame, players, { selected, cones: options.cones, trail: options.trail });
    publish(players);
  }

  // --- the panels and the published state ------------------------------------------------------

  function clock(cycle) {
    const seconds = Math.floor((cycle * (Number(game.serverParams.simulator_step) || 100)) / 1000);
    return `${String(Math.floor(seconds / 60)).padStart(2, "0")}:${String(seconds % 60).padStart(2, "0")}`;
  }

  function modeClass(name) {
    if (name === "play_on") return "play_on";
    if (name.startsWith("goal_") && !name.startsWith("goal_kick")) return "goal";
    return STOPPED.test(name) ? "stop" : "";
  }

  function publish(players) {
    const g = game, k = frame;
    const cycle = g.time[k];
    let first = k;
    while (first > 0 && g.time[first - 1] === cycle) first -= 1;
    const mode = g.playModes[g.mode[k]].name;
    const team = g.teams[g.team[k]];
    $("team-l").textContent = team.left || "—";
    $("team-r").textContent = team.right || "—";
    $("score-l").textContent = String(team.scoreL);
    $("score-r").textContent = String(team.scoreR);
    const pm = $("play-mode");
    pm.textContent = mode ? mode.replace(/_/g, " ") : "–";
    pm.className = `mode ${modeClass(mode)}`;
    $("clock").textContent = clock(cycle);
    $("cycle").textContent = String(cycle);
    $("stoppage").textContent = k > first ? ` (+${k - first})` : "";
    $("penalties").textContent = team.penalties
      ? `penalties ${team.penalties[0]}/${team.penalties[0] + team.penalties[1]} – ${team.penalties[2]}/${team.penalties[2] + team.penalties[3]}` : "";
    $("seek").value = String(k);
    if (document.activeElement !== $("goto")) $("goto").value = String(cycle);
    $("play-icon").setAttribute("d", playing ? "M6 4h4v16H6zM14 4h4v16h-4z" : "M7 4v16l13-8z");
    const shown = updateMessages(cycle);
    updatePlayerInfo(players);
    window.viewerState = {
      ready: true, error: null, loading: false, file: g.name, version: g.version,
      frames: g.frames, frame: k, cycle, stoppage: k - first, firstCycle: g.time[0], lastCycle: g.time[g.frames - 1],
      playMode: mode, teams: [team.left, team.right], score: [team.scoreL, team.scoreR], penalties: team.penalties,
      playing, speed, options: { ...options }, selected, following,
      ball: { x: g.ball[4 * k], y: g.ball[4 * k + 1], vx: g.ball[4 * k + 2], vy: g.ball[4 * k + 3] },
      players,
      messages: g.messages.slice(0, shown).filter((m) => !m.text.startsWith("(team_graphic")).map((m) => ({ ...m })),
      canvas: { width: canvas.width, height: canvas.height, dpr: pitch.view.dpr, scale: pitch.view.scale,
        playerRadius: pitch.playerRadius() * pitch.view.dpr, ballRadius: pitch.ballRadius() * pitch.view.dpr },
    };
  }

  function classify(text) {
    if (text.startsWith("(result")) return ["result", "result"];
    if (text.startsWith("(referee")) return ["referee", "referee"];
    if (text.startsWith("(coach") || text.startsWith("(online_coach") || text.startsWith("(say")) return ["coach", "coach"];
    return ["", ""];
  }

  function buildMessages() {
    const list = $("messages");
    list.textContent = "";
    messageItems = [];
    messagesShown = -1;
    let graphics = 0;
    for (const m of game.messages) {
      if (m.text.startsWith("(team_graphic")) { graphics += 1; messageItems.push(null); continue; }
      const li = document.createElement("li");
      const [cls, who] = classify(m.text);
      li.className = `${cls} future`;
      const t = document.createElement("span");
      t.className = "t";
      t.textContent = String(m.time);
      li.append(t);
      if (who) {
        const w = document.createElement("span");
        w.className = "who";
        w.textContent = who;
        li.append(w);
      }
      li.append(document.createTextNode(m.text));
      li.addEventListener("click", () => seekCycle(m.time));
      list.append(li);
      messageItems.push(li);
    }
    const n = messageItems.filter(Boolean).length;
    $("msg-count").textContent = n ? `(${n}${graphics ? `, ${graphics} team-graphic tiles hidden` : ""})` : "";
    if (!n) {
      const li = document.createElement("li");
      li.className = "empty";
      li.textContent = "This log has no msg lines (referee, coach and player messages are logged with record_messages on).";
      list.append(li);
    }
  }

  /* Marks the messages up to `cycle` as past; returns how many are. */
  function updateMessages(cycle) {
    const msgs = game.messages;
    let lo = 0, hi = msgs.length;
    while (lo < hi) { const mid = (lo + hi) >> 1; if (msgs[mid].time <= cycle) lo = mid + 1; else hi = mid; }
    if (lo !== messagesShown) {
      let lastPast = null;
      messageItems.forEach((li, i) => {
        if (!li) return;
        li.classList.toggle("future", i >= lo);
        if (i < lo) lastPast = li;
      });
      if (lastPast) lastPast.scrollIntoView({ block: "nearest" });
      messagesShown = lo;
    }
    return lo;
  }

  function updatePlayerInfo(players) {
    const box = $("player-info");
    if (selected < 0) { box.textContent = "Click a player to follow their state."; return; }
    const p = players[selected];
    const flags = Object.entries(STATE).filter(([, bit]) => p.state & bit).map(([name]) => name.toLowerCase()).join(" ");
    const rows = [
      ["player", `${p.side === "l" ? "left" : "right"} ${p.unum}${p.goalie ? " (goalie)" : ""}, type ${p.type}`],
      ["position", `${p.x.toFixed(2)}, ${p.y.toFixed(2)}`],
      ["velocity", `${p.vx.toFixed(3)}, ${p.vy.toFixed(3)}`],
      ["body / neck", `${p.body.toFixed(1)}° / ${p.neck.toFixed(1)}°`],
      ["view", `${p.viewQuality === "h" ? "high" : "low"}, ${p.viewWidth}°`],
      ["stamina", `${p.stamina.toFixed(0)}${p.capacity === null ? "" : ` (capacity ${p.capacity.toFixed(0)})`}`],
      ["effort / recovery", `${p.effort.toFixed(3)} / ${p.recovery.toFixed(3)}`],
      ["state", flags || "disabled"],
    ];
    const table = document.createElement("table");
    for (const [a, b] of rows) {
      const tr = table.insertRow();
      tr.insertCell().textContent = a;
      tr.insertCell().textContent = b;
    }
    box.replaceChildren(table);
  }

  /* Goals (and halves) on the seek bar. */
  function drawMarks() {
    const w = marks.clientWidth, h = marks.clientHeight, dpr = window.devicePixelRatio || 1;
    marks.width = Math.round(w * dpr);
    marks.height = Math.round(h * dpr);
    const c = marks.getContext("2d");
    c.setTransform(dpr, 0, 0, dpr, 0, 0);
    c.clearRect(0, 0, w, h);
    if (!game || game.frames < 2) return;
    const pad = 8;
    const xOf = (k) => pad + ((w - 2 * pad) * k) / (game.frames - 1);
    let prev = null;
    for (let k = 0; k < game.frames; k++) {
      const team = game.teams[game.team[k]];
      if (prev && (team.scoreL !== prev.scoreL || team.scoreR !== prev.scoreR)) {
        c.fillStyle = team.scoreL !== prev.scoreL ? COLORS.left : COLORS.right;
        c.fillRect(xOf(k) - 1.5, 2, 3, 7);
      }
      prev = team;
      const mode = game.playModes[game.mode[k]].name;
      if (k > 0 && game.mode[k] !== game.mode[k - 1] && mode === "first_half_over") {
        c.fillStyle = "rgba(255,255,255,0.5)";
        c.fillRect(xOf(k) - 0.5, h - 9, 1, 7);
      }
    }
  }

  // --- input ---------------------------------------------------------------------------------

  function pick(ev) {
    if (!game) return;
    const rect = canvas.getBoundingClientRect();
    const [x, y] = pitch.toField(ev.clientX - rect.left, ev.clientY - rect.top);
    let best = -1, bestD = (window.Pitch.PLAYER_R * 1.6) ** 2;
    for (let j = 0; j < N; j++) {
      const at = frame * N + j;
      const d = (game.x[at] - x) ** 2 + (game.y[at] - y) ** 2;
      if (d < bestD) { best = j; bestD = d; }
    }
    select(best);
  }

  function select(j) { selected = j; draw(); }

  function onKey(ev) {
    const target = ev.target;
    if (target && (target.tagName === "INPUT" && target.type === "number" || target.tagName === "SELECT")) return;
    if (ev.ctrlKey || ev.metaKey || ev.altKey) return;
    const k = ev.key;
    const handled = {
      " ": () => toggle(),
      ArrowRight: () => (ev.shiftKey ? stepCycles(10) : step(1)),
      ArrowLeft: () => (ev.shiftKey ? stepCycles(-10) : step(-1)),
      PageDown: () => stepCycles(100),
      PageUp: () => stepCycles(-100),
      Home: () => step(-Infinity),
      End: () => step(Infinity),
      "]": () => faster(1),
      "[": () => faster(-1),
      "+": () => faster(1),
      "-": () => faster(-1),
      v: () => setOption("cones", !options.cones),
      t: () => setOption("trail", !options.trail),
      o: () => $("file-input").click(),
      Escape: () => select(-1),
    }[k.length === 1 ? k.toLowerCase() : k];
    if (handled) {
      ev.preventDefault();
      handled();
    }
  }

  function setOption(name, value) { options[name] = value; draw(); }

  $("btn-play").addEventListener("click", (e) => { toggle(); e.currentTarget.blur(); });
  $("btn-back").addEventListener("click", (e) => { step(-1); e.currentTarget.blur(); });
  $("btn-fwd").addEventListener("click", (e) => { step(1); e.currentTarget.blur(); });
  $("btn-start").addEventListener("click", (e) => { step(-Infinity); e.currentTarget.blur(); });
  $("btn-end").addEventListener("click", (e) => { step(Infinity); e.currentTarget.blur(); });
  $("seek").addEventListener("input", (e) => { const k = Number(e.target.value); pause(); seekFrame(k); });
  $("speed").addEventListener("change", (e) => { setSpeed(e.target.value); e.target.blur(); });
  $("goto").addEventListener("change", (e) => { const c = Number(e.target.value); pause(); seekCycle(c); e.target.blur(); });
  $("file-input").addEventListener("change", (e) => { if (e.target.files[0]) loadFile(e.target.files[0]); e.target.value = ""; });
  canvas.addEventListener("click", pick);
  document.addEventListener("keydown", onKey);

  const drop = $("drop");
  document.addEventListener("dragover", (e) => { e.preventDefault(); drop.classList.add("over"); });
  document.addEventListener("dragleave", (e) => { if (!e.relatedTarget) drop.classList.remove("over"); });
  document.addEventListener("drop", (e) => {
    e.preventDefault();
    drop.classList.remove("over");
    const file = e.dataTransfer && e.dataTransfer.files[0];
    if (file) loadFile(file);
  });

  new ResizeObserver(() => { draw(); drawMarks(); }).observe($("pitch"));

  window.viewer = { load, loadBytes, loadUrl, loadFile, seekFrame, seekCycle, step, play, pause, toggle, setSpeed,
    setOption, select, fieldToCanvas: pitch.fieldToCanvas, colors: { ...COLORS } };

  const query = new URLSearchParams(location.search);
  const url = query.get("rcg");
  if (url && query.get("follow")) followUrl(url);
  else if (url) loadUrl(url);
  else drop.classList.add("shown");
})();
