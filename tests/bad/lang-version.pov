#version 3.5;
