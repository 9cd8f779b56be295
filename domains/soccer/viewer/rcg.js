/* Reading rcg game logs (text versions 4-6, as rcssserver 19 and mpades write them) in the
 * browser, as rcssmonitor's ParserV4 does: header, server_param, player_param, player_type,
 * playmode, team, msg and show lines.  Within a show line the optional parts are optional:
 * the arm's point, (fp ...), the stamina capacity, (f ...) and the 12th count.
 *
 *   RcgLog.parse(text, name) -> game   (throws RcgLog.RcgError "NAME:LINE: reason")
 *
 * The game keeps one frame per show line in typed arrays (players in the order l1..l11,
 * r1..r11), with the play mode and team line in force at that line. */
(function (global) {
  "use strict";

  const N = 22;

  class RcgError extends Error {}

  /* Player state bits (rcssserver src/types.h). */
  const STATE = {
    STAND: 0x1, KICK: 0x2, KICK_FAULT: 0x4, GOALIE: 0x8, CATCH: 0x10, CATCH_FAULT: 0x20,
    BALL_COLLIDE: 0x400, PLAYER_COLLIDE: 0x800, TACKLE: 0x1000, TACKLE_FAULT: 0x2000,
    POST_COLLIDE: 0x10000, FOUL_CHARGED: 0x20000, YELLOW_CARD: 0x40000, RED_CARD: 0x80000,
  };

  const PARAM = /\(([A-Za-z_0-9]+) ("[^"]*"|[^()\s]+)\)/g;
  const PLAYMODE = /^\(playmode (-?\d+) ([a-z_]+)\)\s*$/;
  const TEAM = /^\(team (-?\d+) (\S+) (\S+) (-?\d+) (-?\d+)(?: (-?\d+) (-?\d+) (-?\d+) (-?\d+))?\)\s*$/;
  const MSG = /^\(msg (-?\d+) (\d+) "(.*)"\)\s*$/s;

  function params(line) {
    const out = {};
    for (const m of line.matchAll(PARAM)) {
      const text = m[2];
      out[m[1]] = text.startsWith('"') ? text.slice(1, -1) : Number(text);
    }
    return out;
  }

  function allocate(n) {
    const f64 = () => new Float64Array(n * N);
    return {
      frames: n,
      time: new Int32Array(n), mode: new Int32Array(n), team: new Int32Array(n),
      ball: new Float64Array(n * 4),
      x: f64(), y: f64(), vx: f64(), vy: f64(), body: f64(), neck: f64(),
      state: new Int32Array(n * N), type: new Int16Array(n * N),
      viewQuality: new Uint8Array(n * N), viewWidth: new Float32Array(n * N),
      stamina: f64(), effort: new Float32Array(n * N), recovery: new Float32Array(n * N),
      capacity: new Float64Array(n * N).fill(NaN),
      pointX: new Float64Array(n * N).fill(NaN), pointY: new Float64Array(n * N).fill(NaN),
      focus: new Int8Array(n * N).fill(-1),
    };
  }

  /* One show line into frame k of g; tokens are the line with its parentheses as spaces. */
  function parseShow(line, g, k) {
    const t = line.replace(/[()]/g, " ").trim().split(/\s+/);
    let i = 0;
    const num = (what) => {
      const v = Number(t[i]);
      if (t[i] === undefined || Number.isNaN(v)) {
        throw new Error(`malformed show line: ${what} expected at token ${i + 1}, got ${t[i] === undefined ? "the end" : JSON.stringify(t[i])}`);
      }
      i += 1;
      return v;
    };
    const word = (w) => {
      if (t[i] !== w) throw new Error(`malformed show line: '${w}' expected at token ${i + 1}, got ${t[i] === undefined ? "the end" : JSON.stringify(t[i])}`);
      i += 1;
    };
    word("show");
    g.time[k] = num("time");
    if (t[i] === "pm") i += 2;  // the monitor protocol's (pm N) (tm L R SL SR), never in logs
    if (t[i] === "tm") i += 5;
    word("b");
    for (let j = 0; j < 4; j++) g.ball[4 * k + j] = num("ball");
    const seen = new Uint8Array(N);
    for (let p = 0; p < N; p++) {
      const side = t[i];
      if (side !== "l" && side !== "r") {
        throw new Error(`malformed show line at player ${p + 1} of 22: side expected, got ${side === undefined ? "the end" : JSON.stringify(side)}`);
      }
      i += 1;
      const unum = num("unum");
      if (!(unum >= 1 && unum <= 11) || seen[(side === "l" ? 0 : 11) + unum - 1]) {
        throw new Error(`malformed show line: bad or repeated player (${side} ${unum})`);
      }
      const j = (side === "l" ? 0 : 11) + unum - 1;
      seen[j] = 1;
      const at = k * N + j;
      g.type[at] = num("type");
      const st = t[i];
      const state = st !== undefined && st.startsWith("0x") ? parseInt(st.slice(2), 16) : Number(st);
      if (Number.isNaN(state)) throw new Error(`malformed show line: state of (${side} ${unum})`);
      g.state[at] = state;
      i += 1;
      g.x[at] = num("x"); g.y[at] = num("y"); g.vx[at] = num("vx"); g.vy[at] = num("vy");
      g.body[at] = num("body"); g.neck[at] = num("neck");
      if (t[i] !== "v") { g.pointX[at] = num("point x"); g.pointY[at] = num("point y"); }
      word("v");
      g.viewQuality[at] = t[i] === "h" ? 1 : 0;
      i += 1;
      g.viewWidth[at] = num("view width");
      if (t[i] === "fp") { i += 3; }
      word("s");
      g.stamina[at] = num("stamina"); g.effort[at] = num("effort"); g.recovery[at] = num("recovery");
      if (t[i] !== "f" && t[i] !== "c") g.capacity[at] = num("capacity");
      if (t[i] === "f") {
        g.focus[at] = (t[i + 1] === "l" ? 0 : 11) + Number(t[i + 2]) - 1;
        i += 3;
      }
      word("c");
      let counts = 0;
      while (i < t.length && t[i] !== "l" && t[i] !== "r") { num("count"); counts += 1; }
      if (counts < 11 || counts > 12) throw new Error(`malformed show line: (${side} ${unum}) has ${counts} counts (11 or 12 expected)`);
    }
  }

  /* Parse a whole log; name says which file in errors. */
  function parse(text, name = "game") {
    if (text.startsWith("[")) throw new RcgError(`${name}: JSON game logs (game_log_version -1) are not supported`);
    if (!text.startsWith("ULG")) throw new RcgError(`${name}:1: not a game log (no ULG header)`);
    const version = Number(text[3]);
    if (![4, 5, 6].includes(version)) throw new RcgError(`${name}:1: binary or unknown rcg version; text v4-v6 only`);
    const lines = text.split("\n");
    let shows = 0;
    for (const line of lines) if (line.startsWith("(show ")) shows += 1;
    const g = allocate(shows);
    Object.assign(g, {
      name, version, serverParams: {}, playerParams: {}, playerTypes: [],
      playModes: [{ time: 0, name: "" }], teams: [{ time: 0, left: "", right: "", scoreL: 0, scoreR: 0, penalties: null }],
      messages: [], skipped: 0,
    });
    let k = 0;
    for (let n = 1; n < lines.length; n++) {
      const line = lines[n];
      if (!line.trim()) continue;
      try {
        if (line.startsWith("(show ")) {
          parseShow(line, g, k);
          g.mode[k] = g.playModes.length - 1;
          g.team[k] = g.teams.length - 1;
          k += 1;
        } else if (line.startsWith("(playmode ")) {
          const m = PLAYMODE.exec(line);
          if (!m) throw new Error("malformed playmode line");
          g.playModes.push({ time: Number(m[1]), name: m[2] });
        } else if (line.startsWith("(team ")) {
          const m = TEAM.exec(line);
          if (!m) throw new Error("malformed team line (needs 5 or 9 fields)");
          g.teams.push({
            time: Number(m[1]), left: m[2] === "null" ? "" : m[2], right: m[3] === "null" ? "" : m[3],
            scoreL: Number(m[4]), scoreR: Number(m[5]),
            penalties: m[6] === undefined ? null : [m[6], m[7], m[8], m[9]].map(Number),
          });
        } else if (line.startsWith("(msg ")) {
          const m = MSG.exec(line);
          if (!m) throw new Error('malformed msg line (needs (msg T BOARD "TEXT"))');
          g.messages.push({ time: Number(m[1]), board: Number(m[2]), text: m[3] });
        } else if (line.startsWith("(server_param ")) {
          g.serverParams = params(line.slice(14));
        } else if (line.startsWith("(player_param ")) {
          g.playerParams = params(line.slice(14));
        } else if (line.startsWith("(player_type ")) {
          g.playerTypes.push(params(line.slice(13)));
        } else {
          g.skipped += 1;  // rcssmonitor skips records it does not know
        }
      } catch (exc) {
        throw new RcgError(`${name}:${n + 1}: ${exc.message}`);
      }
    }
    if (shows === 0) throw new RcgError(`${name}: no show lines: nothing to play`);
    return g;
  }

  global.RcgLog = { parse, RcgError, STATE, N };
})(typeof window !== "undefined" ? window : globalThis);
