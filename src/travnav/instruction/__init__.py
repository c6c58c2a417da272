"""Instruction understanding: landmarks and whether the instruction makes them traversable."""

from travnav.instruction.types import InstructionParser, Landmark, ParseResult

__all__ = ["InstructionParser", "Landmark", "ParseResult"]
