import { describe, expect, it } from 'vitest';
import { PlaybackClock } from './playback-clock';

describe('PlaybackClock', () => {
  it('plays at the take rate whatever the display rate', () => {
    const clock = new PlaybackClock();
    clock.setTake(335, 30);
    clock.play();
    for (let i = 0; i < 60; i++) clock.advance(1 / 60); // one second of 60 Hz display
    expect(clock.frame).toBe(30);
    clock.pause();
    expect(clock.playing).toBe(false);
    expect(clock.frame).toBe(30);
  });

  it('steps, seeks and clamps to the take', () => {
    const clock = new PlaybackClock();
    clock.setTake(100, 25);
    clock.step(-1);
    expect(clock.frame).toBe(0);
    clock.seek(500);
    expect(clock.frame).toBe(99);
    clock.step(-3);
    expect(clock.frame).toBe(96);
  });

  it('loops, or stops at the end when not looping', () => {
    const clock = new PlaybackClock();
    clock.setTake(10, 10);
    clock.seek(8);
    clock.play();
    clock.advance(0.3);
    expect(clock.frame).toBe(1);
    clock.setLoop(false);
    clock.seek(8);
    clock.advance(0.5);
    expect(clock.frame).toBe(9);
    expect(clock.playing).toBe(false);
  });

  it('tells listeners of frame and play-state changes only', () => {
    const clock = new PlaybackClock();
    clock.setTake(100, 30);
    const heard: string[] = [];
    clock.subscribe((f, p) => heard.push(`${f}${p ? 'p' : ''}`));
    clock.play();
    clock.advance(0.01); // still frame 0
    clock.advance(0.03);
    clock.pause();
    expect(heard).toEqual(['0p', '1p', '1']);
  });
});
