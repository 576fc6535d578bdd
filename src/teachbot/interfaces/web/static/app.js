// teachbot's page: plain JS, no build step. Server data is only ever set as text.
"use strict";

const T = {
  en: {
    title: "teachbot", phase: "Phase", held: "Holding", last_action: "Last action",
    imagined: "(imagined scene: nothing moves for real)", head_camera: "Head camera",
    arm_camera: "Arm camera", conversation: "Conversation", send: "Send", speak: "speak",
    controls: "Base and arm", forward: "Forward", left: "Left", right: "Right", back: "Back",
    stop: "STOP", grip: "Grip", release: "Release",
    teacher: "Teacher's panel (tracking Q-learning)", t_left: "left", t_right: "right",
    t_up: "up", t_down: "down", t_catch: "catch", t_step: "let it choose", t_good: "good",
    t_bad: "bad", t_reset: "new episode", memory: "Memory", objects: "Objects",
    words: "Learned words", places: "Places", you: "You", robot: "Robot", forget: "forget",
    rename: "rename", rename_prompt: "New name for this object:",
    rename_word_prompt: "New spelling of this word:", nothing: "nothing",
    moving: "moving", still: "still", discussed: "Under discussion", play: "▶",
    placeholder: "Say something: what is this? this is a ball; bring the red ball",
    state: "state", action: "action", episode: "episode", steps: "steps",
    judge: "judge the last action: good or bad", record: "● hold to talk",
    not_heard: "(not understood)",
  },
  ar: {
    title: "تيتش بوت", phase: "المرحلة", held: "يحمل", last_action: "آخر حركة",
    imagined: "(مشهد متخيل: لا شيء يتحرك فعلا)", head_camera: "كاميرا الرأس",
    arm_camera: "كاميرا الذراع", conversation: "المحادثة", send: "أرسل", speak: "انطق",
    controls: "القاعدة والذراع", forward: "إلى الأمام", left: "يسار", right: "يمين",
    back: "إلى الخلف", stop: "قف", grip: "أمسك", release: "أفلت",
    teacher: "لوحة المعلم (تعلم التتبع)", t_left: "يسار", t_right: "يمين", t_up: "فوق",
    t_down: "تحت", t_catch: "امسك", t_step: "دعه يختار", t_good: "جيد", t_bad: "سيء",
    t_reset: "جولة جديدة", memory: "الذاكرة", objects: "الأشياء", words: "كلمات متعلمة",
    places: "الأماكن", you: "أنت", robot: "الروبوت", forget: "انس", rename: "أعد التسمية",
    rename_prompt: "الاسم الجديد لهذا الشيء:",
    rename_word_prompt: "التهجئة الجديدة لهذه الكلمة:", nothing: "لا شيء", moving: "يتحرك",
    still: "ساكن", discussed: "موضوع الحديث", play: "▶",
    placeholder: "قل شيئا: ما هذا؟ هذه كرة؛ أحضر الكرة الحمراء",
    state: "الحالة", action: "الحركة", episode: "الجولة", steps: "الخطوات",
    judge: "احكم على آخر حركة: جيد أو سيء", record: "● اضغط وتكلم (بالإنجليزية)",
    not_heard: "(لم أفهم)", "simulator arm camera": "كاميرا ذراع المحاكي",
    "kinematic model": "نموذج حركي",
  },
};
// Arabic teacher words go to the server as Arabic (it understands both).
const TEACH_AR = { left: "يسار", right: "يمين", up: "فوق", down: "تحت", catch: "امسك",
                   good: "جيد", bad: "سيء" };

let lang = localStorage.getItem("teachbot-lang") || "en";
const client = Math.random().toString(36).slice(2, 12);
let moving = false;
let lastState = null;

const $ = (id) => document.getElementById(id);
const t = (key) => (T[lang] && T[lang][key]) || T.en[key] || key;

async function api(path, options = {}) {
  const headers = { "X-Teachbot-Client": client, ...(options.headers || {}) };
  if (options.json !== undefined) {
    headers["Content-Type"] = "application/json";
    options.body = JSON.stringify(options.json);
  }
  const response = await fetch(path, { ...options, headers, credentials: "same-origin" });
  if (response.status === 401) {
    showError("401: open the link with ?token= that 'teachbot serve' printed");
    throw new Error("unauthorised");
  }
  const type = response.headers.get("content-type") || "";
  const data = type.includes("json") ? await response.json() : await response.blob();
  if (!response.ok) {
    showError((data && data.error) || response.statusText);
    throw new Error(String(data && data.error));
  }
  showError("");
  return data;
}

function showError(text) { $("error").textContent = text; }

function setLang(next) {
  lang = next;
  localStorage.setItem("teachbot-lang", lang);
  document.documentElement.lang = lang;
  document.documentElement.dir = lang === "ar" ? "rtl" : "ltr";
  document.querySelectorAll("[data-i18n]").forEach((el) => { el.textContent = t(el.dataset.i18n); });
  $("say-text").placeholder = t("placeholder");
  $("lang-en").setAttribute("aria-pressed", String(lang === "en"));
  $("lang-ar").setAttribute("aria-pressed", String(lang === "ar"));
  if (lastState) renderState(lastState);
}

// ------------------------------------------------------------------ conversation

function addLine(who, text, audioUrl) {
  const li = document.createElement("li");
  li.className = who;
  const name = document.createElement("span");
  name.className = "who";
  name.textContent = t(who === "you" ? "you" : "robot") + ":";
  const body = document.createElement("span");
  body.className = "text";
  body.textContent = text;
  body.dir = "auto";
  li.append(name, body);
  if (audioUrl) {
    const audio = new Audio(audioUrl);
    const play = document.createElement("button");
    play.type = "button";
    play.className = "play";
    play.textContent = t("play");
    play.addEventListener("click", () => audio.play());
    li.append(" ", play);
    li.dataset.audio = audioUrl;
    audio.play().catch(() => {});  // the browser may refuse autoplay: the button stays
  }
  $("log").append(li);
  $("log").scrollTop = $("log").scrollHeight;
}

$("say-form").addEventListener("submit", async (event) => {
  event.preventDefault();
  const text = $("say-text").value.trim();
  if (!text) return;
  $("say-text").value = "";
  addLine("you", text);
  try {
    const data = await api("/api/say", { method: "POST",
                                         json: { text, speak: $("say-speak").checked } });
    addLine("robot", data.turn.reply || "", data.turn.audio_url);
    refreshAll();
  } catch (e) { /* shown */ }
});

// Speech for /api/listen, where the browser allows a microphone: 16-bit PCM WAV, made here.
function wavOf(chunks, rate) {
  const n = chunks.reduce((k, c) => k + c.length, 0);
  const view = new DataView(new ArrayBuffer(44 + 2 * n));
  const text = (at, s) => [...s].forEach((ch, i) => view.setUint8(at + i, ch.charCodeAt(0)));
  text(0, "RIFF"); view.setUint32(4, 36 + 2 * n, true); text(8, "WAVEfmt ");
  view.setUint32(16, 16, true); view.setUint16(20, 1, true); view.setUint16(22, 1, true);
  view.setUint32(24, rate, true); view.setUint32(28, 2 * rate, true);
  view.setUint16(32, 2, true); view.setUint16(34, 16, true); text(36, "data");
  view.setUint32(40, 2 * n, true);
  let at = 44;
  for (const c of chunks) for (const v of c) {
    view.setInt16(at, Math.max(-1, Math.min(1, v)) * 32767, true); at += 2;
  }
  return new Blob([view], { type: "audio/wav" });
}

if (navigator.mediaDevices && window.AudioContext) {
  const button = $("record");
  button.hidden = false;
  let rec = null;
  const start = async () => {
    try {
      const stream = await navigator.mediaDevices.getUserMedia({ audio: true });
      const ctx = new AudioContext();
      const source = ctx.createMediaStreamSource(stream);
      const node = ctx.createScriptProcessor(4096, 1, 1);
      const chunks = [];
      node.onaudioprocess = (e) => chunks.push(new Float32Array(e.inputBuffer.getChannelData(0)));
      source.connect(node); node.connect(ctx.destination);
      rec = { stream, ctx, node, chunks };
    } catch (e) { showError(String(e)); }
  };
  const finish = async () => {
    if (!rec) return;
    const { stream, ctx, node, chunks } = rec;
    rec = null;
    node.disconnect(); stream.getTracks().forEach((tr) => tr.stop());
    const body = wavOf(chunks, ctx.sampleRate);
    await ctx.close();
    try {
      const data = await api("/api/listen", { method: "POST", body,
                                              headers: { "Content-Type": "audio/wav" } });
      addLine("you", data.heard || t("not_heard"));
      addLine("robot", data.turn ? data.turn.reply : data.reply,
              data.turn && data.turn.audio_url);
      refreshAll();
    } catch (e) { /* shown */ }
  };
  button.addEventListener("pointerdown", start);
  button.addEventListener("pointerup", finish);
  button.addEventListener("pointerleave", finish);
}

// ------------------------------------------------------------------ cameras

async function drawCamera(name) {
  const canvas = $("cam-" + name);
  try {
    const [view, blob] = await Promise.all([api("/api/view/" + name),
                                            api("/api/camera/" + name + ".png")]);
    const bitmap = await createImageBitmap(blob);
    canvas.width = bitmap.width;
    canvas.height = bitmap.height;
    const g = canvas.getContext("2d");
    g.drawImage(bitmap, 0, 0);
    g.direction = "ltr";  // labels read left to right over the image in both layouts
    g.textAlign = "left";
    g.font = "12px sans-serif";
    for (const obj of view.objects) {
      const [x, y, w, h] = obj.box;
      const px = x * canvas.width, py = y * canvas.height;
      g.strokeStyle = obj.referent ? "#ff1744" : "#ffffff";
      g.lineWidth = obj.referent ? 3 : 1.5;
      g.strokeRect(px, py, w * canvas.width, h * canvas.height);
      const label = [obj.label, obj.colour, obj.shape || obj.kind].filter(Boolean).join(" ");
      g.fillStyle = "rgba(0,0,0,.6)";
      g.fillRect(px, Math.max(0, py - 14), g.measureText(label).width + 6, 14);
      g.fillStyle = obj.referent ? "#ff8a80" : "#fff";
      g.fillText(label, px + 3, Math.max(11, py - 3));
    }
    canvas.dataset.frame = String(view.frame);
    canvas.dataset.objects = String(view.objects.length);
  } catch (e) { /* shown */ }
}

// ------------------------------------------------------------------ state and motion

function renderState(s) {
  lastState = s;
  $("phase").textContent = s.phase;
  $("held").textContent = s.held || t("nothing");
  const a = s.last_action;
  $("last-action").textContent = a ? `${a.name}${a.target ? " " + a.target : ""}: ` +
    (a.ok ? "ok" : "failed") + (a.cause ? ` (${a.cause})` : "") : "-";
  $("imagined").hidden = !s.imagined;
  moving = s.moving;
  $("motion-state").textContent = `${moving ? t("moving") : t("still")} · base ` +
    s.base_pose.map((v) => v.toFixed(2)).join(", ");
  $("motion-state").dataset.moving = String(moving);
  $("discussed").textContent = s.referent ? `${t("discussed")}: ${s.referent.description}` : "";
  const joints = $("joints");
  if (!joints.childElementCount) {
    for (const name of Object.keys(s.joints)) {
      const label = document.createElement("label");
      const span = document.createElement("span");
      span.textContent = name;
      const input = document.createElement("input");
      input.type = "range"; input.min = "-3.2"; input.max = "3.2"; input.step = "0.05";
      input.value = String(s.joints[name]);
      input.dataset.joint = name;
      input.addEventListener("change", () =>
        api("/api/arm", { method: "POST", json: { joints: { [name]: Number(input.value) } } })
          .then(renderState).catch(() => {}));
      label.append(span, input);
      joints.append(label);
    }
  }
}

async function refreshState() {
  try { renderState(await api("/api/state")); } catch (e) { /* shown */ }
}

const DRIVE = { forward: [0.2, 0], back: [-0.2, 0], left: [0, 0.6], right: [0, -0.6] };
document.querySelectorAll("[data-drive]").forEach((button) => {
  button.addEventListener("click", async () => {
    const [linear, angular] = DRIVE[button.dataset.drive];
    try {
      renderState(await api("/api/base", { method: "POST",
                                           json: { linear, angular, seconds: 3 } }));
    } catch (e) { /* shown */ }
  });
});
$("stop").addEventListener("click", async () => {
  // over the events socket first: it has a connection of its own, while the browser's
  // few HTTP connections may all be waiting for the robot during a long skill
  if (events && events.readyState === WebSocket.OPEN) {
    events.send(JSON.stringify({ type: "stop" }));
  }
  try { renderState(await api("/api/stop", { method: "POST" })); } catch (e) { /* shown */ }
});
$("grip").addEventListener("click", () => api("/api/grip", { method: "POST" })
  .then(renderState).catch(() => {}));
$("release").addEventListener("click", () => api("/api/release", { method: "POST" })
  .then(renderState).catch(() => {}));

// While the base moves the page keeps talking, so the watchdog knows someone is watching.
setInterval(() => { if (moving) api("/api/heartbeat", { method: "POST" }).catch(() => {}); }, 300);

// ------------------------------------------------------------------ teacher's panel

function renderTeacher(s) {
  const table = $("qtable");
  table.textContent = "";
  const head = document.createElement("tr");
  head.append(document.createElement("th"));
  for (const a of s.actions) {
    const th = document.createElement("th");
    th.textContent = t("t_" + a);
    head.append(th);
  }
  table.append(head);
  const values = s.q.flat();
  const top = Math.max(1e-9, ...values.map(Math.abs));
  s.q.forEach((row, i) => {
    const tr = document.createElement("tr");
    if (i + 1 === s.state) tr.className = "current";
    const th = document.createElement("th");
    th.textContent = String(i + 1);
    tr.append(th);
    row.forEach((v) => {
      const td = document.createElement("td");
      td.textContent = v.toFixed(2);
      const k = Math.abs(v) / top;
      td.style.background = v >= 0 ? `rgba(46,125,50,${k})` : `rgba(198,40,40,${k})`;
      td.style.color = k > 0.6 ? "#fff" : "#222";
      tr.append(td);
    });
    table.append(tr);
  });
  table.dataset.updates = String(s.updates);
  table.dataset.q = JSON.stringify(s.q);
  const last = s.last ? ` · ${t("action")}: ${t("t_" + s.last.action)}` : "";
  $("teach-state").textContent = `${t(s.env)} · ${t("state")} ${s.state} · ${t("episode")} ${s.episode} · ` +
    `${t("steps")} ${s.steps}${last}` + (s.awaiting_judgement ? ` · ${t("judge")}` : "");
  const g = $("offset").getContext("2d");
  g.fillStyle = "#222"; g.fillRect(0, 0, 120, 120);
  g.strokeStyle = "#666"; g.strokeRect(48, 48, 24, 24);
  g.fillStyle = "#ff5252";
  g.beginPath();
  g.arc(60 + s.offset[0] * 60, 60 + s.offset[1] * 60, 6, 0, 2 * Math.PI);
  g.fill();
}

document.querySelectorAll("[data-teach]").forEach((button) => {
  button.addEventListener("click", async () => {
    const key = button.dataset.teach;
    const word = lang === "ar" && TEACH_AR[key] ? TEACH_AR[key] : key;
    try {
      renderTeacher(await api("/api/teach", { method: "POST", json: { word } }));
    } catch (e) { /* shown */ }
  });
});

// ------------------------------------------------------------------ memory

async function refreshMemory() {
  let m;
  try { m = await api("/api/memory"); } catch (e) { return; }
  const objects = $("mem-objects");
  objects.textContent = "";
  for (const o of m.objects) {
    const li = document.createElement("li");
    li.dataset.id = String(o.id);
    li.append([o.colour, o.type].filter(Boolean).join(" ") + (o.place ? ` @ ${o.place}` : ""));
    const forget = document.createElement("button");
    forget.type = "button"; forget.textContent = t("forget"); forget.className = "forget";
    forget.addEventListener("click", () => api(`/api/memory/objects/${o.id}`,
                                               { method: "DELETE" }).then(refreshMemory)
      .catch(() => {}));
    const rename = document.createElement("button");
    rename.type = "button"; rename.textContent = t("rename"); rename.className = "rename";
    rename.addEventListener("click", () => {
      const name = prompt(t("rename_prompt"), o.type);
      if (name) api(`/api/memory/objects/${o.id}/rename`, { method: "POST", json: { name } })
        .then(refreshMemory).catch(() => {});
    });
    li.append(forget, rename);
    objects.append(li);
  }
  const words = $("mem-words");
  words.textContent = "";
  for (const w of m.words) {
    const li = document.createElement("li");
    const path = `/api/memory/words/${w.language}/${encodeURIComponent(w.word)}`;
    li.dataset.word = w.word; li.dataset.language = w.language;
    const text = document.createElement("span");
    text.textContent = `${w.word} (${w.language}) → ${w.concept}`;
    text.dir = "auto";
    const forget = document.createElement("button");
    forget.type = "button"; forget.textContent = t("forget"); forget.className = "forget";
    forget.addEventListener("click", () => api(path, { method: "DELETE" })
      .then(refreshMemory).catch(() => {}));
    const rename = document.createElement("button");
    rename.type = "button"; rename.textContent = t("rename"); rename.className = "rename";
    rename.addEventListener("click", () => {
      const name = prompt(t("rename_word_prompt"), w.word);
      if (name) api(`${path}/rename`, { method: "POST", json: { name } })
        .then(refreshMemory).catch(() => {});
    });
    li.append(text, forget, rename);
    words.append(li);
  }
  const places = $("mem-places");
  places.textContent = "";
  for (const p of m.places) {
    const li = document.createElement("li");
    li.textContent = p.name;
    places.append(li);
  }
}

// ------------------------------------------------------------------ events

let events = null;

function connectEvents() {
  const scheme = location.protocol === "https:" ? "wss" : "ws";
  const ws = new WebSocket(`${scheme}://${location.host}/api/events?client=${client}`);
  events = ws;
  ws.addEventListener("message", (msg) => {
    const data = JSON.parse(msg.data);
    if (data.type === "state" && data.state) { renderState(data.state); return; }
    if (data.type !== "event") return;
    if (data.event === "learned") { refreshMemory(); api("/api/teach").then(renderTeacher); }
    if (data.event === "moved") refreshState();
  });
  ws.addEventListener("close", () => setTimeout(connectEvents, 2000));
}

function refreshAll() { refreshState(); refreshMemory(); drawCamera("head"); drawCamera("arm"); }

$("lang-en").addEventListener("click", () => setLang("en"));
$("lang-ar").addEventListener("click", () => setLang("ar"));
setLang(lang);
refreshAll();
api("/api/teach").then(renderTeacher).catch(() => {});
connectEvents();
// one round of polls at a time: while a skill holds the robot they would pile up
let polling = false;
setInterval(async () => {
  if (polling) return;
  polling = true;
  try { await Promise.all([drawCamera("head"), drawCamera("arm"), refreshState()]); }
  finally { polling = false; }
}, 800);
