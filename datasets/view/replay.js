// crisp view FILE: the replay's frames (the server sends them once, in batches, after the
// scene) played on the page: play/pause, a time slider, a speed. The page shows a frame as it
// shows a live state; a jump (the slider, a seek) rebuilds what depends on the frames before
// it (the plots, the largest error, the trail).
"use strict";

class ReplayPlayer {
  // show(frames, index, jumped): display frame `index`; jumped: not the one after the last shown.
  constructor(description, show) {
    this.description = description;
    this.show = show;
    this.frames = [];
    this.current = -1;
    this.time = 0;
    this.playing = true;
    this.speed = 1;
    this.lastNow = null;
    this.slider = $("replay-slider");
    this.button = $("replay-play");
    $("replay").hidden = false;
    this.button.addEventListener("click", () => this.setPlaying(!this.playing));
    this.slider.addEventListener("input", () => this.seek(Number(this.slider.value)));
    $("replay-speed").addEventListener("change", (e) => { this.speed = Number(e.target.value); });
  }

  add(message) {
    for (const f of message.frames) this.frames.push(f);
    $("frames").textContent = `${this.frames.length} of ${this.description.frames}`;
    if (message.last) this.ready();
  }

  ready() {
    this.slider.max = this.frames.length - 1;
    document.body.dataset.replay = "ready";
    this.seek(0);
  }

  setPlaying(playing) {
    if (playing && this.current >= this.frames.length - 1) this.seek(0);  // again from the start
    this.playing = playing;
    this.button.textContent = playing ? "pause" : "play";
    document.body.dataset.playing = playing ? "yes" : "no";
    this.lastNow = null;
  }

  seek(index) {
    index = Math.max(0, Math.min(this.frames.length - 1, index));
    this.time = this.frames[index].t;
    this.display(index);
  }

  display(index) {
    if (index === this.current) return;
    const jumped = index !== this.current + 1;
    this.current = index;
    this.slider.value = index;
    const f = this.frames[index];
    $("replay-time").textContent =
      `${f.t.toFixed(3)} / ${this.frames[this.frames.length - 1].t.toFixed(3)} s`;
    this.show(this.frames, index, jumped);
  }

  // The newest frame at or before the replay's time.
  indexAt(time) {
    let lo = 0, hi = this.frames.length - 1;
    while (lo < hi) {
      const mid = (lo + hi + 1) >> 1;
      if (this.frames[mid].t <= time + 1e-9) lo = mid; else hi = mid - 1;
    }
    return lo;
  }

  // Each animation frame: the replay's clock runs at the chosen speed while playing.
  step(now) {
    if (!this.playing || this.frames.length === 0 || this.current < 0) {
      this.lastNow = now;
      return;
    }
    if (this.lastNow !== null) this.time += ((now - this.lastNow) / 1000) * this.speed;
    this.lastNow = now;
    const target = this.indexAt(this.time);
    // Frames passed over in one animation frame are shown in order (the plots get each).
    for (let i = this.current + 1; i <= target && target - this.current < 90; ++i) this.display(i);
    this.display(target);
    if (this.current >= this.frames.length - 1) this.setPlaying(false);
  }
}
